//! `--set KEY=VALUE` overrides, applied to the TOML tree before the schema is read, so an
//! overridden value is checked exactly like a written one.

/// Splits one `KEY=VALUE` override (the form of `validation run --set`), trimming both
/// sides; the message names what is wrong.
pub fn parse_override(s: &str) -> Result<(String, String), String> {
    let (k, v) = s
        .split_once('=')
        .ok_or_else(|| format!("`{s}` is not KEY=VALUE (for example numerics.dx=0.01)"))?;
    if k.trim().is_empty() {
        return Err(format!("`{s}` has an empty key"));
    }
    Ok((k.trim().to_string(), v.trim().to_string()))
}

/// Sets `key` (dotted path, `[i]` for array elements) in the TOML tree to `value`, parsed as a
/// TOML value when it parses (numbers, booleans, arrays, inline tables), else as a string.
/// The key's parent must exist; the key itself may be new (then the schema decides).
pub fn apply_override(tree: &mut toml::Table, key: &str, value: &str) -> Result<(), String> {
    apply_override_value(tree, key, parse_value(value))
}

/// An override's value as TOML: parsed as a TOML value when it parses (numbers, booleans,
/// arrays, inline tables), else a string.
pub fn parse_value(value: &str) -> toml::Value {
    match format!("v = {value}").parse::<toml::Table>() {
        Ok(mut t) => t.remove("v").expect("key v was just written"),
        Err(_) => toml::Value::String(value.to_string()),
    }
}

/// Sets `key` (as in [`apply_override`]) to a TOML value.
pub fn apply_override_value(
    tree: &mut toml::Table,
    key: &str,
    parsed: toml::Value,
) -> Result<(), String> {
    let segments = parse_key(key)?;
    let (last, parents) = segments.split_last().ok_or("empty key")?;
    set_in_table(tree, parents, last, parsed, key)
}

#[derive(Debug, Clone)]
enum Seg {
    Key(String),
    Index(usize),
}

fn parse_key(key: &str) -> Result<Vec<Seg>, String> {
    let mut out = Vec::new();
    for part in key.split('.') {
        let (name, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if name.is_empty() {
            return Err(format!(
                "`{key}` is not a key path (write e.g. numerics.dx or blocks[0].phase)"
            ));
        }
        out.push(Seg::Key(name.to_string()));
        while !rest.is_empty() {
            let close = rest
                .find(']')
                .ok_or_else(|| format!("unclosed `[` in `{key}`"))?;
            let idx: usize = rest[1..close]
                .parse()
                .map_err(|_| format!("`{}` is not an array index in `{key}`", &rest[1..close]))?;
            out.push(Seg::Index(idx));
            rest = &rest[close + 1..];
            if !rest.is_empty() && !rest.starts_with('[') {
                return Err(format!("`{key}` is not a key path"));
            }
        }
    }
    Ok(out)
}

fn set_in_table(
    tree: &mut toml::Table,
    parents: &[Seg],
    last: &Seg,
    value: toml::Value,
    key: &str,
) -> Result<(), String> {
    let mut cur: &mut toml::Value = match parents.first() {
        None => {
            return match last {
                Seg::Key(k) => {
                    tree.insert(k.clone(), value);
                    Ok(())
                }
                Seg::Index(_) => Err(format!("`{key}` is not a key path")),
            }
        }
        Some(Seg::Key(k)) => tree
            .get_mut(k)
            .ok_or_else(|| format!("no section `{k}` in the case to override"))?,
        Some(Seg::Index(_)) => return Err(format!("`{key}` is not a key path")),
    };
    let mut walked = match &parents[0] {
        Seg::Key(k) => k.clone(),
        Seg::Index(_) => unreachable!(),
    };
    for seg in &parents[1..] {
        cur = match seg {
            Seg::Key(k) => {
                walked.push('.');
                walked.push_str(k);
                cur.get_mut(k.as_str())
                    .ok_or_else(|| format!("no key `{walked}` in the case to override"))?
            }
            Seg::Index(i) => {
                walked.push_str(&format!("[{i}]"));
                let arr = cur
                    .as_array_mut()
                    .ok_or_else(|| format!("`{walked}` indexes something that is not an array"))?;
                let len = arr.len();
                arr.get_mut(*i).ok_or_else(|| {
                    format!("index {i} is out of range (the array has {len} elements)")
                })?
            }
        };
    }
    match last {
        Seg::Key(k) => {
            let t = cur
                .as_table_mut()
                .ok_or_else(|| format!("`{walked}` is not a table, so it has no key `{k}`"))?;
            t.insert(k.clone(), value);
        }
        Seg::Index(i) => {
            let arr = cur
                .as_array_mut()
                .ok_or_else(|| format!("`{walked}` is not an array"))?;
            let len = arr.len();
            let slot = arr.get_mut(*i).ok_or_else(|| {
                format!("index {i} is out of range (the array has {len} elements)")
            })?;
            *slot = value;
        }
    }
    Ok(())
}
