//! `fdcert analyze --shard I/N`, `fdcert certify --validate N --shard I/N`
//! and `fdcert merge` as a batch system runs them: the merged output equals
//! the unsharded run's byte for byte (JSON document, table and the files of
//! `--out`), and parts that do not make one run are refused with exit
//! status 2 and one line.

use std::path::Path;
use std::process::{Command, Output};

fn fdcert(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fdcert")).args(args).output().expect("the binary runs")
}

fn ok(out: Output) -> Vec<u8> {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    out.stdout
}

/// The pitot example of Wheeler et al. shortened to 2.5 minutes (bounded
/// superposition, three thresholds), and an exact plant-filter run.
fn specs(dir: &Path) -> Vec<String> {
    let pitot = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/pitot.toml")).unwrap();
    let short = pitot.replace("horizon = 24000", "horizon = 3000").replace("every = 600", "every = 250");
    assert_ne!(short, pitot, "the example's horizon and sampling are where this test expects them");
    let path = dir.join("pitot_short.toml");
    std::fs::write(&path, short).unwrap();
    let plant = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/plant_filter.toml").to_string();
    vec![path.display().to_string(), plant]
}

#[test]
fn merged_shards_print_and_write_what_the_whole_run_does() {
    let dir = tempfile::tempdir().unwrap();
    for spec in specs(dir.path()) {
        let whole = ok(fdcert(&["analyze", &spec, "--json"]));
        for n in [1usize, 2, 5] {
            let mut parts = Vec::new();
            // Written in reverse, so that the merge orders them itself.
            for i in (0..n).rev() {
                let part = dir.path().join(format!("part{i}of{n}.json"));
                std::fs::write(&part, ok(fdcert(&["analyze", &spec, "--shard", &format!("{i}/{n}")]))).unwrap();
                parts.push(part.display().to_string());
            }
            let mut args = vec!["merge"];
            args.extend(parts.iter().map(String::as_str));
            let mut json = args.clone();
            json.push("--json");
            assert!(ok(fdcert(&json)) == whole, "{spec}: {n} shards merged differ from the whole run");
            let table = ok(fdcert(&args));
            assert_eq!(table, ok(fdcert(&["analyze", &spec])), "{spec}: tables differ");
        }
    }
    // --out: the same files with the same bytes.
    let spec = &specs(dir.path())[0];
    let (a, b) = (dir.path().join("whole"), dir.path().join("merged"));
    ok(fdcert(&["analyze", spec, "--out", a.to_str().unwrap()]));
    let parts: Vec<String> = (0..2)
        .map(|i| {
            let p = dir.path().join(format!("out{i}.json"));
            std::fs::write(&p, ok(fdcert(&["analyze", spec, "--shard", &format!("{i}/2")]))).unwrap();
            p.display().to_string()
        })
        .collect();
    ok(fdcert(&["merge", &parts[0], &parts[1], "--out", b.to_str().unwrap()]));
    for f in ["metrics.csv", "metrics.svg"] {
        assert!(std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap(), "{f} differs");
    }
}

fn refused(args: &[&str]) -> String {
    let out = fdcert(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {}", String::from_utf8_lossy(&out.stdout));
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    err
}

#[test]
fn parts_that_do_not_make_one_analysis_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let spec = &specs(dir.path())[0];
    let write = |name: &str, args: &[&str]| {
        let p = dir.path().join(name);
        std::fs::write(&p, ok(fdcert(args))).unwrap();
        p.display().to_string()
    };
    let p0 = write("p0.json", &["analyze", spec, "--shard", "0/3"]);
    let p1 = write("p1.json", &["analyze", spec, "--shard", "1/3"]);
    let other = write("other.json", &["analyze", spec, "--shard", "2/3", "--at", "5,10"]);
    assert!(refused(&["merge", &p0, &p1]).contains("shard 2/3 is missing"));
    assert!(refused(&["merge", &p0, &p1, &p1]).contains("shard 1/3 is given twice"));
    assert!(refused(&["merge", &p0, &p1, &other]).contains("other.json: run_digest = \"sha256:"));
    assert!(refused(&["merge", &p0, &p1, &other]).contains("a shard of another run than"));
    assert!(refused(&["analyze", spec, "--shard", "3/3"]).contains("below the shard count"));
    assert!(refused(&["analyze", spec, "--shard", "two"]).contains("is not I/N"));
    assert!(refused(&["analyze", spec, "--shard", "0/2", "--json"]).contains("cannot be used with"));
    let not_a_part = write("duplex.json", &["duplex", "--json"]);
    assert!(refused(&["merge", &not_a_part]).contains("duplex.json"));
}

#[test]
fn merged_validation_shards_print_what_the_whole_validation_does() {
    let dir = tempfile::tempdir().unwrap();
    let spec = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/certify_ar1.toml");
    let run = ["certify", spec, "--validate", "6000", "--seed", "9"];
    let whole = ok(fdcert(&[&run[..], &["--json"]].concat()));
    let parts: Vec<String> = (0..4)
        .rev()
        .map(|i| {
            let p = dir.path().join(format!("v{i}.json"));
            let shard = format!("{i}/4");
            std::fs::write(&p, ok(fdcert(&[&run[..], &["--shard", &shard]].concat()))).unwrap();
            p.display().to_string()
        })
        .collect();
    let args: Vec<&str> = std::iter::once("merge").chain(parts.iter().map(String::as_str)).collect();
    assert!(ok(fdcert(&[&args[..], &["--json"]].concat())) == whole, "merged validation differs");
    assert_eq!(ok(fdcert(&args)), ok(fdcert(&run)), "tables differ");
    assert!(refused(&["merge", &parts[0], &parts[1]]).contains("is missing"));
    let analyze = dir.path().join("a.json");
    let pitot = &specs(dir.path())[0];
    std::fs::write(&analyze, ok(fdcert(&["analyze", pitot, "--shard", "0/1"]))).unwrap();
    assert!(refused(&["merge", &parts[0], analyze.to_str().unwrap()]).contains("not a shard of the same command"));
    assert!(refused(&["certify", spec, "--shard", "0/2"]).contains("--validate"));
    assert!(
        refused(&["certify", spec, "--validate", "100", "--validate-rel", "0.1", "--shard", "0/2"])
            .contains("cannot be used with")
    );
}

/// The run digest is of the normalised spec (parsed and written again), not of the file: shards of
/// one spec written as TOML and as JSON, with keys in another order, merge into the whole run.
#[test]
fn shards_of_one_spec_in_toml_and_json_merge() {
    let dir = tempfile::tempdir().unwrap();
    let toml_spec = &specs(dir.path())[0];
    let table: toml::Value = toml::from_str(&std::fs::read_to_string(toml_spec).unwrap()).unwrap();
    let json_spec = dir.path().join("pitot_short.json");
    std::fs::write(&json_spec, serde_json::to_string(&table).unwrap()).unwrap();
    let write = |name: &str, spec: &str, shard: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, ok(fdcert(&["analyze", spec, "--at", "250,3000", "--shard", shard]))).unwrap();
        p.display().to_string()
    };
    let p0 = write("p0.json", toml_spec, "0/2");
    let p1 = write("p1.json", json_spec.to_str().unwrap(), "1/2");
    let whole = ok(fdcert(&["analyze", toml_spec, "--at", "250,3000", "--json"]));
    assert!(ok(fdcert(&["merge", &p0, &p1, "--json"])) == whole, "merged differs from the whole run");
}
