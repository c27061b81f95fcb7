//! The partial document of a sharded run (`analyze --shard I/N`, `certify
//! --validate N --shard I/N`): one envelope for both, with its format, the
//! fdcert version, the normalised spec and the flags that determine the
//! numbers, a digest of those (the run) and a digest of the whole part, so
//! that `fdcert merge` refuses parts of other runs and edited parts, naming
//! the file and the field (docs/python.md, "Shards").  A digest detects
//! mixing and accidental or hand edits; it is no signature: whoever edits a
//! part and recomputes its digests is not detected by them.

use super::CliError;
use super::Session;
use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::Value;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// The format of partial documents this fdcert writes and reads (those of
/// fdcert before format 2 had no `format` key and are refused).
pub(super) const FORMAT: u64 = 2;

/// What a command's shard carries inside the envelope.
pub(super) trait Payload: Serialize + DeserializeOwned {
    /// The command, the envelope's `fdcert_partial`.
    const COMMAND: &'static str;
    /// The command's spec as parsed: serialised again, the normalised spec
    /// (defaults filled in; neither the file's layout nor its syntax counts).
    type Spec: Serialize + DeserializeOwned;
    /// The flags that change the numbers.
    type Options: Serialize + DeserializeOwned;
}

/// A partial document, as written and as read back.
#[derive(Serialize)]
#[serde(bound = "P: Payload")]
pub(super) struct PartialDocument<P: Payload> {
    /// The command whose shard this is.
    pub fdcert_partial: String,
    /// [`FORMAT`].
    pub format: u64,
    /// The version of fdcert that wrote it.
    pub fdcert_version: String,
    /// The spec file as it was named (messages only; not in the run digest).
    pub spec_name: String,
    /// The normalised spec.
    pub spec: P::Spec,
    /// The flags that change the numbers.
    pub options: P::Options,
    /// SHA-256 of the command, format, fdcert version, normalised spec and options.
    pub run_digest: String,
    /// The shard's numbers.
    pub payload: P,
    /// SHA-256 of every other field of this document.
    #[serde(skip_serializing_if = "String::is_empty")]
    pub part_digest: String,
}

/// What the run digest covers.
#[derive(Serialize)]
struct Run<'a, S, O> {
    command: &'a str,
    format: u64,
    fdcert_version: &'a str,
    spec: &'a S,
    options: &'a O,
}

/// `sha256:` and the hex digest of `value` serialised as JSON (typed values
/// only: their fields in declaration order, numbers in shortest round-trip form).
fn sha256(value: &impl Serialize) -> Result<String, CliError> {
    let bytes = serde_json::to_vec(value).map_err(|e| CliError::Internal(e.to_string()))?;
    let hex: String = Sha256::digest(&bytes).iter().map(|b| format!("{b:02x}")).collect();
    Ok(format!("sha256:{hex}"))
}

impl<P: Payload> PartialDocument<P> {
    /// The part of a run, sealed with its digests.
    pub(crate) fn new(spec_name: &Path, spec: P::Spec, options: P::Options, payload: P) -> Result<Self, CliError> {
        let mut doc = PartialDocument {
            fdcert_partial: P::COMMAND.into(),
            format: FORMAT,
            fdcert_version: env!("CARGO_PKG_VERSION").into(),
            spec_name: spec_name.display().to_string(),
            spec,
            options,
            run_digest: String::new(),
            payload,
            part_digest: String::new(),
        };
        doc.run_digest = doc.run()?;
        doc.part_digest = sha256(&doc)?;
        Ok(doc)
    }

    /// The run digest of this document's spec and options.
    fn run(&self) -> Result<String, CliError> {
        sha256(&Run {
            command: &self.fdcert_partial,
            format: self.format,
            fdcert_version: &self.fdcert_version,
            spec: &self.spec,
            options: &self.options,
        })
    }

    /// Prints the document (or hands it to the Python package).
    pub(crate) fn emit(&self, session: &Session) -> Result<(), CliError> {
        session.emit_json(&serde_json::to_value(self).map_err(|e| CliError::Internal(e.to_string()))?)
    }

    /// A part read back from `file`: of this format and fdcert version, with
    /// every field present and no other, and both digests matching.
    fn read(file: &Path, doc: &Value) -> Result<Self, CliError> {
        let refuse = |m: String| refused(file, m);
        let Some(fields) = doc.as_object() else { return Err(refuse("not a JSON object".into())) };
        match fields.get("format") {
            Some(v) if v.as_u64() == Some(FORMAT) => {}
            Some(v) => {
                return Err(refuse(format!("format = {v}: this fdcert reads partial documents of format {FORMAT}")));
            }
            None => {
                return Err(refuse(format!(
                    "format: missing (a part of an fdcert before format {FORMAT}, or not a part); write it again"
                )));
            }
        }
        let version: String = field(file, fields, "fdcert_version")?;
        if version != env!("CARGO_PKG_VERSION") {
            return Err(refuse(format!(
                "fdcert_version = {version:?}: this is fdcert {}; run every shard and the merge with one version",
                env!("CARGO_PKG_VERSION")
            )));
        }
        const KEYS: [&str; 9] = [
            "fdcert_partial",
            "format",
            "fdcert_version",
            "spec_name",
            "spec",
            "options",
            "run_digest",
            "payload",
            "part_digest",
        ];
        if let Some(k) = fields.keys().find(|k| !KEYS.contains(&k.as_str())) {
            return Err(refuse(format!("{k}: not a field of a partial document")));
        }
        let mut part = PartialDocument {
            fdcert_partial: field(file, fields, "fdcert_partial")?,
            format: FORMAT,
            fdcert_version: version,
            spec_name: field(file, fields, "spec_name")?,
            spec: field(file, fields, "spec")?,
            options: field(file, fields, "options")?,
            run_digest: field(file, fields, "run_digest")?,
            payload: field(file, fields, "payload")?,
            part_digest: String::new(),
        };
        let given: String = field(file, fields, "part_digest")?;
        if given != sha256(&part)? {
            return Err(refuse(
                "part_digest: does not match the part's contents (edited or damaged since it was written): write the \
                 shard again"
                    .into(),
            ));
        }
        part.part_digest = given;
        if part.run_digest != part.run()? {
            return Err(refuse("run_digest: does not match the part's spec, options and fdcert version".into()));
        }
        Ok(part)
    }
}

fn refused(file: &Path, m: String) -> CliError {
    CliError::Input(format!("{}: {m}", file.display()))
}

/// The field `name` of a part, typed.
fn field<T: DeserializeOwned>(file: &Path, fields: &serde_json::Map<String, Value>, name: &str) -> Result<T, CliError> {
    let v = fields.get(name).ok_or_else(|| refused(file, format!("{name}: missing")))?;
    T::deserialize(v).map_err(|e| refused(file, format!("{name}: {e}")))
}

/// The parts of one run read from their documents (in the order given):
/// each as [`PartialDocument::read`] checks it, all with the first's run digest.
pub(super) fn read_all<P: Payload>(docs: &[(PathBuf, Value)]) -> Result<Vec<PartialDocument<P>>, CliError> {
    let parts = docs.iter().map(|(p, d)| PartialDocument::<P>::read(p, d)).collect::<Result<Vec<_>, _>>()?;
    if let Some(((p, _), part)) = docs.iter().zip(&parts).find(|(_, d)| d.run_digest != parts[0].run_digest) {
        return Err(CliError::Input(format!(
            "{}: run_digest = {:?}: a shard of another run than {} (its spec, options or fdcert version differ)",
            p.display(),
            part.run_digest,
            docs[0].0.display()
        )));
    }
    Ok(parts)
}
