//! The files opened lately, kept across runs in the user's configuration folder.

use std::path::{Path, PathBuf};

const MAX_RECENT: usize = 10;

#[derive(Debug, Default)]
pub struct RecentFiles {
    paths: Vec<PathBuf>,
    /// Where the list lives; `None` keeps it in memory only (tests).
    store: Option<PathBuf>,
}

impl RecentFiles {
    /// `$XDG_CONFIG_HOME/cagefree/recent.json` (or `~/.config/...`).
    pub fn default_store() -> Option<PathBuf> {
        let config = std::env::var_os("XDG_CONFIG_HOME")
            .map(PathBuf::from)
            .or_else(|| std::env::var_os("HOME").map(|home| PathBuf::from(home).join(".config")))?;
        Some(config.join("cagefree").join("recent.json"))
    }

    /// Reads the list; an unreadable one is an empty list (it is a convenience, not data).
    pub fn load(store: Option<PathBuf>) -> Self {
        let paths = store
            .as_ref()
            .and_then(|store| std::fs::read_to_string(store).ok())
            .and_then(|text| serde_json::from_str(&text).ok())
            .unwrap_or_default();
        Self { paths, store }
    }

    pub fn paths(&self) -> &[PathBuf] {
        &self.paths
    }

    /// Puts `path` first. Fails if the list could not be written (it is still updated in memory).
    pub fn add(&mut self, path: &Path) -> Result<(), RecentFilesError> {
        let path = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_owned());
        self.paths.retain(|p| *p != path);
        self.paths.insert(0, path);
        self.paths.truncate(MAX_RECENT);
        let Some(store) = &self.store else {
            return Ok(());
        };
        let write = || -> std::io::Result<()> {
            if let Some(folder) = store.parent() {
                std::fs::create_dir_all(folder)?;
            }
            let json = serde_json::to_string_pretty(&self.paths).map_err(std::io::Error::other)?;
            std::fs::write(store, json)
        };
        write().map_err(|source| RecentFilesError {
            store: store.clone(),
            source,
        })
    }
}

/// The recent-files list could not be written.
#[derive(Debug, thiserror::Error)]
#[error("could not remember recent files in {}: {source}", .store.display())]
pub struct RecentFilesError {
    store: PathBuf,
    source: std::io::Error,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn newest_first_without_duplicates_and_kept_across_loads() {
        let folder = std::env::temp_dir().join(format!("cagefree-recent-{}", std::process::id()));
        let store = folder.join("recent.json");
        let mut recent = RecentFiles::load(Some(store.clone()));
        for name in ["a.ply", "b.ply", "a.ply"] {
            recent.add(Path::new(name)).unwrap();
        }
        let names: Vec<_> = recent
            .paths()
            .iter()
            .map(|p| p.file_name().unwrap().to_owned())
            .collect();
        assert_eq!(names, ["a.ply", "b.ply"]);
        assert_eq!(RecentFiles::load(Some(store)).paths(), recent.paths());
        std::fs::remove_dir_all(folder).unwrap();
    }
}
