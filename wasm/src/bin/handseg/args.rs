//! The command-line arguments after the subcommand: `--flag`, `--option value` (or
//! `--option=value`) and positional arguments, in order.
use std::collections::BTreeMap;

/// Command-line arguments after the subcommand: `--flag`, `--option value` (or
/// `--option=value`) and positional arguments, in order.
pub struct Args {
    pub positional: Vec<String>,
    pub flags: Vec<String>,
    pub options: BTreeMap<String, String>,
}

impl Args {
    /// Splits `args`; options named in `with_value` take the next argument as their value.
    pub fn parse(args: &[String], with_value: &[&str]) -> Result<Args, String> {
        let mut out = Args { positional: Vec::new(), flags: Vec::new(), options: BTreeMap::new() };
        let mut it = args.iter();
        while let Some(arg) = it.next() {
            let Some(name) = arg.strip_prefix("--") else {
                out.positional.push(arg.clone());
                continue;
            };
            if let Some((key, value)) = name.split_once('=') {
                out.options.insert(key.to_string(), value.to_string());
            } else if with_value.contains(&name) {
                let value = it.next().ok_or_else(|| format!("--{name} needs a value"))?;
                out.options.insert(name.to_string(), value.clone());
            } else {
                out.flags.push(name.to_string());
            }
        }
        Ok(out)
    }

    /// Fails on flags and options the subcommand does not know.
    pub fn only(&self, known: &[&str]) -> Result<(), String> {
        match self.flags.iter().chain(self.options.keys()).find(|k| !known.contains(&k.as_str())) {
            Some(k) => Err(format!("unknown option --{k}")),
            None => Ok(()),
        }
    }

    pub fn flag(&self, name: &str) -> bool {
        self.flags.iter().any(|f| f == name)
    }
}
