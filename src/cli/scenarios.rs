//! `fuzzynav scenarios`: the scenarios built into the binary, by the names every command
//! takes in place of a file, and `--write DIR` to copy them out for editing.

use std::path::PathBuf;

use anyhow::Context;

use crate::scenario::BUNDLED;

/// Arguments of `fuzzynav scenarios`.
#[derive(Debug, Clone, clap::Args)]
pub struct ScenariosArgs {
    /// Write every built-in scenario to this folder as NAME.ron (existing files are kept).
    #[arg(long, value_name = "DIR")]
    pub write: Option<PathBuf>,
}

/// Runs the subcommand.
pub fn run(args: &ScenariosArgs) -> anyhow::Result<()> {
    if let Some(dir) = &args.write {
        super::create_dir(dir)?;
        let mut out = String::new();
        for bundled in BUNDLED {
            let path = dir.join(format!("{}.ron", bundled.name));
            if path.exists() {
                out.push_str(&format!("{} exists, kept\n", path.display()));
                continue;
            }
            crate::files::write_atomically(&path, bundled.text.as_bytes())
                .with_context(|| format!("writing {}", path.display()))?;
            out.push_str(&format!("{}\n", path.display()));
        }
        return super::print_out(&out);
    }
    let width = BUNDLED.iter().map(|b| b.name.len()).max().unwrap_or(0);
    let mut out = String::new();
    for bundled in BUNDLED {
        out.push_str(&format!(
            "{:<width$}  {}\n",
            bundled.name,
            bundled.summary()
        ));
    }
    out.push_str(
        "\nGive a name in place of a file (`fuzzynav run deep_u_trap`); a file of that name \
         in the current folder wins.\n",
    );
    super::print_out(&out)
}
