//! `--export-designs`: one design file per front member, `designs/design-<id>.toml`, the base
//! design with the member's variables written in (operating and model variables are not design
//! keys and are left out; the file's header comment names them).

use crate::error::Error;
use crate::number::fmt_value;
use crate::optimize::record::Record;
use crate::optimize::spec::OptimizeStudy;
use std::path::Path;

/// Writes the front's design files into `dir`.
pub fn export(
    os: &OptimizeStudy,
    records: &[Record],
    front: &[usize],
    dir: &Path,
) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let base: toml::Table = toml::from_str(&os.study.base_source).map_err(|e| Error::Output {
        path: os.study.base_design_path.clone(),
        message: e.message().to_string(),
    })?;
    for &i in front {
        let r = &records[i];
        let mut doc = base.clone();
        let mut header = format!(
            "# Front member {} of optimisation `{}` (generation {}), from {}:\n",
            r.id,
            os.study.name,
            r.generation,
            os.study.base_design_path.display()
        );
        for (v, x) in os.variables.iter().zip(&r.x) {
            let value = v.value(*x);
            header.push_str(&format!("#   {} = {}\n", v.key, fmt_value(&value)));
            if v.key.starts_with("operating.") || v.key.starts_with("models.") {
                continue;
            }
            rmct_core::design::set_dotted(&mut doc, &v.key, value).map_err(|e| Error::Output {
                path: dir.to_path_buf(),
                message: e.to_string(),
            })?;
        }
        if let Some(toml::Value::String(name)) = doc.get("name").cloned() {
            doc.insert(
                "name".into(),
                toml::Value::String(format!("{name}-{}-{}", os.study.name, r.id)),
            );
        }
        let text = header
            + &toml::to_string(&doc).map_err(|e| Error::Output {
                path: dir.to_path_buf(),
                message: e.to_string(),
            })?;
        let path = dir.join(format!("design-{}.toml", r.id));
        std::fs::write(&path, text).map_err(|e| Error::io(&path, e))?;
    }
    Ok(())
}
