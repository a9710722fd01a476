//! Whether a `results.csv` row and its `results.jsonl` line say the same thing, from the texts
//! alone (for `studies merge`, which has the shards' `study.json` but not the study): the same
//! point, the same value in every parameter and metric column (numbers compared as numbers, an
//! empty cell as `null`), the same error.

/// `Err` saying where `csv_row` and `json_row` first differ; `header` names the CSV cells,
/// `columns` are the parameter columns (the others, but `point` and `error`, are metrics).
pub(crate) fn csv_json_agree(
    header: &[String],
    columns: &[String],
    csv_row: &str,
    json_row: &str,
) -> Result<(), String> {
    let cells: Vec<String> = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(csv_row.as_bytes())
        .records()
        .next()
        .and_then(|r| r.ok())
        .map(|r| r.iter().map(String::from).collect())
        .ok_or("the results.csv row is not CSV")?;
    if cells.len() != header.len() {
        return Err(format!(
            "the results.csv row has {} cells, the header {}",
            cells.len(),
            header.len()
        ));
    }
    let json: serde_json::Value =
        serde_json::from_str(json_row).map_err(|e| format!("the results.jsonl line: {e}"))?;
    for (name, cell) in header.iter().zip(&cells) {
        let value = match name.as_str() {
            "point" | "error" => &json[name],
            _ if columns.contains(name) => &json["params"][name],
            _ => &json["metrics"][name],
        };
        if !same(cell, value) {
            return Err(format!(
                "`{name}` is `{cell}` in results.csv, {value} in results.jsonl"
            ));
        }
    }
    Ok(())
}

/// A CSV cell and a JSON value agree.
fn same(cell: &str, value: &serde_json::Value) -> bool {
    use serde_json::Value as V;
    match value {
        V::Null => cell.is_empty(),
        V::String(s) => s == cell,
        V::Bool(b) => cell == if *b { "true" } else { "false" },
        // the cell read by the same parser as the JSON (serde_json's float parsing is not
        // always the nearest double: both sides must round alike)
        V::Number(n) => serde_json::from_str::<serde_json::Number>(cell)
            .is_ok_and(|c| c == *n || (c.as_f64().is_some() && c.as_f64() == n.as_f64())),
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_edited_cell_is_found() {
        let header: Vec<String> = ["point", "n", "kind", "torque_nm", "error"]
            .map(String::from)
            .to_vec();
        let columns = vec!["n".to_string(), "kind".to_string()];
        let json =
            r#"{"point":3,"params":{"n":4,"kind":"a"},"metrics":{"torque_nm":0.25},"error":null}"#;
        assert!(csv_json_agree(&header, &columns, "3,4,a,0.25,\n", json).is_ok());
        // a number serde_json does not parse to the nearest double agrees with itself
        let json17 = json.replace("0.25", "0.11499999999999999");
        assert!(csv_json_agree(&header, &columns, "3,4,a,0.11499999999999999,\n", &json17).is_ok());
        let e = csv_json_agree(&header, &columns, "3,4,a,0.26,\n", json).unwrap_err();
        assert!(e.contains("torque_nm"), "{e}");
        assert!(csv_json_agree(&header, &columns, "3,6,a,0.25,\n", json).is_err());
        assert!(csv_json_agree(&header, &columns, "3,4,a,0.25,boom\n", json).is_err());
        assert!(csv_json_agree(&header, &columns, "3,4,a,,\n", json).is_err());
    }
}
