//! docs/guide.md runs end to end: every `fdcert …` command in its ```sh blocks
//! runs (from the repository root; `--out` goes to a temporary directory), and
//! where the guide shows the output in the ```text block after it, the command
//! still prints exactly that.

use std::path::Path;
use std::process::Command;

#[test]
fn every_command_of_the_user_guide_prints_what_the_guide_shows() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let guide = std::fs::read_to_string(root.join("docs/guide.md")).expect("docs/guide.md");
    let blocks: Vec<(&str, String)> = guide
        .split("```")
        .skip(1)
        .step_by(2)
        .map(|b| {
            let (lang, body) = b.split_once('\n').unwrap_or((b, ""));
            (lang.trim(), body.to_string())
        })
        .collect();
    let out_dir = tempfile::tempdir().unwrap();
    let mut ran = 0;
    for (i, (lang, body)) in blocks.iter().enumerate() {
        if *lang != "sh" {
            continue;
        }
        let line = body.trim();
        let Some(rest) = line.strip_prefix("fdcert ") else { continue };
        let mut args: Vec<String> = rest.split_whitespace().map(String::from).collect();
        if let Some(at) = args.iter().position(|a| a == "--out") {
            args[at + 1] = out_dir.path().display().to_string();
        }
        let out = Command::new(env!("CARGO_BIN_EXE_fdcert")).args(&args).current_dir(&root).output().unwrap();
        assert!(out.status.success(), "{line}: {}", String::from_utf8_lossy(&out.stderr));
        if let Some(("text", shown)) = blocks.get(i + 1).map(|(l, b)| (*l, b)) {
            let printed = String::from_utf8_lossy(&out.stdout);
            assert_eq!(
                printed.trim_end(),
                shown.trim_end(),
                "{line}: the guide shows other output than the command prints"
            );
        }
        ran += 1;
    }
    assert!(ran >= 6, "the guide runs {ran} commands");
    assert!(out_dir.path().join("report.html").exists());
}
