//! The data files a design names (the `table` law's torque table, `[propeller.hydro]`'s K_T/K_Q
//! table), read once and shared: a study holds one [`DataFiles`], so each file is read once per
//! study however many design points use it (a swept file name reads each file once).
//!
//! Only successful reads are kept: a file that fails is read again by the next point that names
//! it, and fails with the same error.

use crate::error::Error;
use crate::model::table_file::TableFile;
use rmct_hydro::OpenWaterTable;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// The data files read so far, by path (and the table laws built from them, by path and pole
/// count). Shared between threads: the locks are held only to look up and insert.
#[derive(Debug, Default)]
pub struct DataFiles {
    torque_tables: Mutex<BTreeMap<(PathBuf, u32), Arc<rmct_table::TableLaw>>>,
    open_water: Mutex<BTreeMap<PathBuf, Arc<OpenWaterTable>>>,
}

/// The cached value of `key`, or `read()` (kept on success).
fn cached<K: Ord + Clone, V>(
    map: &Mutex<BTreeMap<K, Arc<V>>>,
    key: &K,
    read: impl FnOnce() -> Result<V, Error>,
) -> Result<Arc<V>, Error> {
    if let Some(v) = map.lock().ok().and_then(|m| m.get(key).cloned()) {
        return Ok(v);
    }
    let v = Arc::new(read()?);
    if let Ok(mut m) = map.lock() {
        // two threads may read the same file at once: the first insert wins, both are equal
        return Ok(m.entry(key.clone()).or_insert(v).clone());
    }
    Ok(v)
}

impl DataFiles {
    /// The table law of the torque table at `path` for an N = `pole_count` coupling
    /// ([`crate::model::table_file::read_table`], [`TableFile::law`]).
    pub fn table_law(
        &self,
        path: &Path,
        pole_count: u32,
    ) -> Result<Arc<rmct_table::TableLaw>, Error> {
        cached(
            &self.torque_tables,
            &(path.to_path_buf(), pole_count),
            || {
                let t: TableFile = crate::model::table_file::read_table(path)?;
                t.law(pole_count)
            },
        )
    }

    /// The K_T/K_Q table at `path`, read by `read` (`crate::model::hydro::read_table`) the
    /// first time.
    pub fn open_water_table(
        &self,
        path: &Path,
        read: impl FnOnce(&Path) -> Result<OpenWaterTable, Error>,
    ) -> Result<Arc<OpenWaterTable>, Error> {
        cached(&self.open_water, &path.to_path_buf(), || read(path))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_is_read_once_and_a_failure_is_not_kept() {
        let dir = std::env::temp_dir().join(format!("rmct-data-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("kq.csv");
        std::fs::write(&p, "J,KT,KQ\n0,0.4,0.06\n1,0.0,0.02\n").unwrap();
        let data = DataFiles::default();
        let read = crate::model::hydro::read_table;
        let a = data.open_water_table(&p, read).unwrap();
        // the file changes on disk: the study keeps the table it read
        std::fs::write(&p, "J,KT,KQ\n0,0.5,0.07\n1,0.0,0.02\n").unwrap();
        let b = data.open_water_table(&p, read).unwrap();
        assert!(Arc::ptr_eq(&a, &b));
        assert_eq!(b.coefficients(0.5), (0.2, 0.04));
        let missing = dir.join("missing.csv");
        assert!(data.open_water_table(&missing, read).is_err());
        std::fs::write(&missing, "0,0.4,0.06\n1,0.0,0.02\n").unwrap();
        assert!(data.open_water_table(&missing, read).is_ok());
        std::fs::remove_dir_all(&dir).ok();
    }
}
