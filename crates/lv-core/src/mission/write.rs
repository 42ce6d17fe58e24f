//! Writing a changed mission document back as TOML with its comments: each changed value is
//! replaced in the original text's syntax tree (`toml_edit`), nothing else is touched.

use crate::params::{KeyPath, KeySegment};
use toml::Value;
use toml_edit::{DocumentMut, Item};

/// An error at a key path (text), for the caller to wrap with the file name.
type WriteError = (String, String);

/// `source` (which parses to `original`) with every scalar of `value` that differs from
/// `original` put in place; see
/// [`super::MissionDocument::to_toml_text`].
pub(super) fn updated_text(
    source: &str,
    original: &Value,
    value: &Value,
    comments: &[(KeyPath, String)],
    note: Option<(&KeyPath, &[String])>,
) -> Result<String, WriteError> {
    let mut doc: DocumentMut = source
        .parse()
        .map_err(|e: toml_edit::TomlError| ("<file>".to_string(), e.message().to_string()))?;
    let mut edits = Vec::new();
    differences(original, value, &mut Vec::new(), &mut edits)?;
    for edit in &edits {
        match edit {
            Edit::Scalar(path, new) => {
                let item = item_mut(&mut doc, path)?;
                let slot = item
                    .as_value_mut()
                    .ok_or_else(|| (path.to_string(), "not a value in the file".to_string()))?;
                let decor = slot.decor().clone();
                *slot = edit_value(new, path)?;
                *slot.decor_mut() = decor;
            }
            Edit::Whole(path, new) => put_whole(&mut doc, path, new)?,
        }
    }
    for (path, comment) in comments {
        if let Some(slot) = line_end_value(&mut doc, path)? {
            let old = slot
                .decor()
                .suffix()
                .and_then(|s| s.as_str())
                .map(source_comment)
                .unwrap_or_default();
            slot.decor_mut().set_suffix(if old.is_empty() {
                format!("  # {comment}")
            } else {
                format!("  # {comment}; {old}")
            });
        }
    }
    if let Some((table, lines)) = note {
        let first_word = lines
            .first()
            .and_then(|l| l.split_whitespace().next())
            .unwrap_or("")
            .to_string();
        let text: String = lines.iter().map(|l| format!("# {l}\n")).collect();
        let keep = |prefix: &str| -> String {
            prefix
                .lines()
                .filter(|l| {
                    first_word.is_empty() || !l.trim_start().starts_with(&format!("# {first_word}"))
                })
                .map(|l| format!("{l}\n"))
                .collect()
        };
        match item_mut(&mut doc, table).ok().and_then(Item::as_table_mut) {
            Some(t) => {
                let old = t.decor().prefix().and_then(|p| p.as_str()).unwrap_or("");
                let new = format!("{}{text}", keep(old));
                t.decor_mut().set_prefix(new);
            }
            None => {
                let old = doc.decor().prefix().and_then(|p| p.as_str()).unwrap_or("");
                let new = format!("{text}{}", keep(old));
                doc.decor_mut().set_prefix(new);
            }
        }
    }
    Ok(doc.to_string())
}

/// The source's own comment in a value's line-end `suffix` (`   # Table 2`), without the
/// note a tool wrote before it (`lvs target (from 98.3); `), so that tuning a value again
/// keeps the comment that says where it came from and replaces only the note.
fn source_comment(suffix: &str) -> String {
    let Some(body) = suffix.trim().strip_prefix('#') else {
        return String::new();
    };
    let body = body.trim();
    let tool_note = ["lvs target (from ", "lvs optimize (from "]
        .iter()
        .any(|p| body.starts_with(p));
    if !tool_note {
        return body.to_string();
    }
    // The note ends at its closing parenthesis; a source comment may follow after "; ".
    match body.find(')') {
        Some(k) => body[k + 1..].trim_start_matches(';').trim().to_string(),
        None => String::new(),
    }
}

/// One change to write: a scalar replaced in place (its comments kept), or a key added or
/// an array or table put in whole.
enum Edit {
    Scalar(KeyPath, Value),
    Whole(KeyPath, Value),
}

/// Collects what differs from `old` in `new`: changed scalars, added keys, and arrays whose
/// length changed or values whose type changed (put in whole). A key removed is refused.
fn differences(
    old: &Value,
    new: &Value,
    at: &mut Vec<KeySegment>,
    out: &mut Vec<Edit>,
) -> Result<(), WriteError> {
    let here = |at: &Vec<KeySegment>| KeyPath(at.clone()).to_string();
    match (old, new) {
        (Value::Table(a), Value::Table(b)) => {
            if let Some(k) = a.keys().find(|k| !b.contains_key(*k)) {
                return Err((here(at), format!("key {k:?} was removed")));
            }
            for (k, vb) in b {
                at.push(KeySegment::Key(k.clone()));
                match a.get(k) {
                    Some(va) => differences(va, vb, at, out)?,
                    None => out.push(Edit::Whole(KeyPath(at.clone()), vb.clone())),
                }
                at.pop();
            }
        }
        (Value::Array(a), Value::Array(b)) if a.len() == b.len() => {
            for (i, (va, vb)) in a.iter().zip(b).enumerate() {
                at.push(KeySegment::Index(i));
                differences(va, vb, at, out)?;
                at.pop();
            }
        }
        (a, b) if a == b => {}
        (Value::Table(_) | Value::Array(_), _) | (_, Value::Table(_) | Value::Array(_)) => {
            out.push(Edit::Whole(KeyPath(at.clone()), new.clone()))
        }
        (_, b) => out.push(Edit::Scalar(KeyPath(at.clone()), b.clone())),
    }
    Ok(())
}

/// Puts `value` at `path` (a key of a table, new or replaced) in the syntax tree, as TOML
/// writes it: a table as a `[table]` section, or inline inside an inline table.
fn put_whole(doc: &mut DocumentMut, path: &KeyPath, value: &Value) -> Result<(), WriteError> {
    let err = |why: &str| (path.to_string(), why.to_string());
    let Some((KeySegment::Key(last), parent)) = path.0.split_last() else {
        return Err(err("cannot put an array element in whole"));
    };
    let mut wrapper = toml::Table::new();
    wrapper.insert(last.clone(), value.clone());
    let text = toml::to_string(&wrapper).map_err(|e| err(&e.to_string()))?;
    let mut parsed: DocumentMut = text
        .parse()
        .map_err(|e: toml_edit::TomlError| err(e.message()))?;
    let item = parsed
        .remove(last)
        .ok_or_else(|| err("the value did not write"))?;
    let parent = item_mut(doc, &KeyPath(parent.to_vec()))?;
    let item = if parent.is_inline_table() {
        Item::Value(
            item.into_value()
                .map_err(|_| err("not a value for an inline table"))?,
        )
    } else {
        item
    };
    let table = parent
        .as_table_like_mut()
        .ok_or_else(|| err("its parent is not a table"))?;
    table.insert(last, item);
    Ok(())
}

/// The item at `path` in the syntax tree.
fn item_mut<'a>(doc: &'a mut DocumentMut, path: &KeyPath) -> Result<&'a mut Item, WriteError> {
    let mut item = doc.as_item_mut();
    for s in &path.0 {
        let next = match s {
            KeySegment::Key(k) => item.get_mut(k.as_str()),
            KeySegment::Index(i) => item.get_mut(*i),
        };
        item = next.ok_or_else(|| (path.to_string(), "no such key in the file".to_string()))?;
    }
    Ok(item)
}

/// The value at `path` when it is a key/value line of a table (so a trailing comment fits).
fn line_end_value<'a>(
    doc: &'a mut DocumentMut,
    path: &KeyPath,
) -> Result<Option<&'a mut toml_edit::Value>, WriteError> {
    let Some((KeySegment::Key(last), parent)) = path.0.split_last() else {
        return Ok(None);
    };
    let parent = item_mut(doc, &KeyPath(parent.to_vec()))?;
    Ok(parent
        .as_table_mut()
        .and_then(|t| t.get_mut(last))
        .and_then(Item::as_value_mut))
}

/// A scalar as a `toml_edit` value.
fn edit_value(v: &Value, path: &KeyPath) -> Result<toml_edit::Value, WriteError> {
    Ok(match v {
        Value::Float(f) => toml_edit::Value::from(*f),
        Value::Integer(i) => toml_edit::Value::from(*i),
        Value::String(s) => toml_edit::Value::from(s.as_str()),
        Value::Boolean(b) => toml_edit::Value::from(*b),
        Value::Datetime(d) => toml_edit::Value::from(
            d.to_string()
                .parse::<toml_edit::Datetime>()
                .map_err(|e| (path.to_string(), e.to_string()))?,
        ),
        Value::Array(_) | Value::Table(_) => return Err((path.to_string(), "not a scalar".into())),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "# top\nname = \"x\"\n\n[flight]\n# azimuth\nazimuth_deg = 193.0   # old comment\nlaw = { type = \"p\", pitch_deg = [1.0, 2.0] }\n\n[[stage]]\nisp = 262 # s\n";

    fn base() -> Value {
        toml::from_str(TEXT).unwrap()
    }

    fn changed(edit: impl Fn(&mut Value)) -> Value {
        let mut v = base();
        edit(&mut v);
        v
    }

    #[test]
    fn unchanged_documents_are_written_back_byte_for_byte() {
        assert_eq!(
            updated_text(TEXT, &base(), &base(), &[], None).unwrap(),
            TEXT
        );
    }

    #[test]
    fn changed_values_are_replaced_in_place_with_their_comments_kept() {
        let v = changed(|v| {
            v["flight"]["azimuth_deg"] = Value::Float(190.125);
            v["flight"]["law"]["pitch_deg"][1] = Value::Float(-7.5);
            v["stage"][0]["isp"] = Value::Float(250.5);
        });
        let out = updated_text(TEXT, &base(), &v, &[], None).unwrap();
        assert_eq!(
            out,
            TEXT.replace("193.0", "190.125")
                .replace("2.0]", "-7.5]")
                .replace("262", "250.5")
        );
        // What is written reads back as the changed document.
        assert_eq!(toml::from_str::<Value>(&out).unwrap(), v);
    }

    #[test]
    fn comments_and_a_note_are_added_where_they_fit() {
        let v = changed(|v| v["flight"]["azimuth_deg"] = Value::Float(190.0));
        let az = KeyPath::parse("flight.azimuth_deg").unwrap();
        let inline = KeyPath::parse("flight.law.pitch_deg[0]").unwrap();
        let flight = KeyPath::parse("flight").unwrap();
        let lines = ["lvs target: tuned".to_string()];
        let comments = [(az, "tuned".to_string()), (inline, "not here".to_string())];
        let out = updated_text(TEXT, &base(), &v, &comments, Some((&flight, &lines))).unwrap();
        // The source's own comment stays after the tool's note.
        assert!(
            out.contains("azimuth_deg = 190.0  # tuned; old comment\n"),
            "{out}"
        );
        assert!(!out.contains("not here"));
        assert!(
            out.contains("\n# lvs target: tuned\n[flight]\n# azimuth\n"),
            "{out}"
        );
        // Writing again replaces the note rather than adding a second one.
        let again = updated_text(
            &out,
            &toml::from_str(&out).unwrap(),
            &v,
            &[],
            Some((&flight, &lines)),
        )
        .unwrap();
        assert_eq!(again.matches("lvs target").count(), 1, "{again}");
    }

    #[test]
    fn a_tools_note_is_replaced_and_the_source_comment_kept() {
        assert_eq!(source_comment("   # Table 2"), "Table 2");
        assert_eq!(source_comment("  # lvs target (from 98.3)"), "");
        assert_eq!(
            source_comment("  # lvs optimize (from 302); paper Sec. 3"),
            "paper Sec. 3"
        );
        assert_eq!(source_comment(""), "");
    }

    #[test]
    fn added_keys_and_replaced_arrays_are_written_and_read_back() {
        let v = changed(|v| {
            let flight = v["flight"].as_table_mut().unwrap();
            flight.insert("extra".into(), Value::Float(1.0));
            flight["law"]
                .as_table_mut()
                .unwrap()
                .insert("offset_deg".into(), Value::Float(2.5));
            let mut wind = toml::Table::new();
            wind.insert("model".into(), Value::String("constant".into()));
            wind.insert("east_mps".into(), Value::Float(6.0));
            let mut env = toml::Table::new();
            env.insert("wind".into(), Value::Table(wind));
            v.as_table_mut()
                .unwrap()
                .insert("environment".into(), Value::Table(env));
            let first = v["stage"][0].clone();
            v["stage"].as_array_mut().unwrap().push(first);
        });
        let out = updated_text(TEXT, &base(), &v, &[], None).unwrap();
        assert_eq!(toml::from_str::<Value>(&out).unwrap(), v, "{out}");
        // The file's comments stay.
        assert!(out.contains("azimuth_deg = 193.0   # old comment"), "{out}");
    }

    #[test]
    fn removed_keys_are_refused_with_their_path() {
        let v = changed(|v| {
            v["flight"].as_table_mut().unwrap().remove("azimuth_deg");
        });
        let (path, reason) = updated_text(TEXT, &base(), &v, &[], None).unwrap_err();
        assert_eq!(path, "flight");
        assert!(reason.contains("removed"), "{reason}");
    }
}
