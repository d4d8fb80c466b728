//! The scenarios and maps opened or saved lately, newest first, kept in the state folder
//! (`recent.txt`, one path a line, beside the recovery copy) so that the Open dialog can
//! offer them again in the next session.

use std::path::{Path, PathBuf};

/// How many files the list keeps.
pub(crate) const RECENT_FILES: usize = 8;

const FILE: &str = "recent.txt";

/// The recent-files list and where it is kept.
#[derive(Debug, Clone, Default)]
pub struct RecentFiles {
    /// The state folder; `None` keeps the list in memory only.
    dir: Option<PathBuf>,
    /// Newest first, at most [`RECENT_FILES`].
    paths: Vec<PathBuf>,
}

impl RecentFiles {
    /// The list kept in `dir`, as a previous session left it (empty when there is none).
    pub fn load(dir: Option<&Path>) -> RecentFiles {
        let paths = dir
            .and_then(|d| std::fs::read_to_string(d.join(FILE)).ok())
            .map(|text| {
                text.lines()
                    .map(str::trim)
                    .filter(|l| !l.is_empty())
                    .map(PathBuf::from)
                    .take(RECENT_FILES)
                    .collect()
            })
            .unwrap_or_default();
        RecentFiles {
            dir: dir.map(Path::to_path_buf),
            paths,
        }
    }

    /// The files, newest first.
    pub fn paths(&self) -> &[PathBuf] {
        &self.paths
    }

    /// Puts `path` first (absolute, once) and writes the list. A failed write only loses
    /// the list, so it is not reported.
    pub fn add(&mut self, path: &Path) {
        let path = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
        self.paths.retain(|p| p != &path);
        self.paths.insert(0, path);
        self.paths.truncate(RECENT_FILES);
        if let Some(dir) = &self.dir {
            let text: String = self
                .paths
                .iter()
                .map(|p| format!("{}\n", p.display()))
                .collect();
            let temp = dir.join("recent.tmp");
            let _ = std::fs::create_dir_all(dir)
                .and_then(|()| std::fs::write(&temp, text))
                .and_then(|()| std::fs::rename(&temp, dir.join(FILE)));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn newest_first_once_each_kept_across_sessions() {
        let dir = std::env::temp_dir().join(format!("fuzzynav-recent-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let mut recent = RecentFiles::load(Some(&dir));
        assert!(recent.paths().is_empty());
        for k in 0..10 {
            recent.add(Path::new(&format!("/maps/{k}.ron")));
        }
        recent.add(Path::new("/maps/5.ron"));
        let again = RecentFiles::load(Some(&dir));
        assert_eq!(again.paths().len(), RECENT_FILES);
        assert_eq!(again.paths()[0], PathBuf::from("/maps/5.ron"));
        assert_eq!(again.paths()[1], PathBuf::from("/maps/9.ron"));
        assert_eq!(
            again
                .paths()
                .iter()
                .filter(|p| p.ends_with("5.ron"))
                .count(),
            1
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
