//! The crate's one XML reader (and escaper), for the two XML files it reads: ELAN `.eaf`
//! annotations (`annotation_io::eaf`) and `.xmlskel` skeletons
//! (`kinematics::hand_model`). The subset both need: elements, attributes, text, comments,
//! CDATA, the `<?xml …?>` declaration and the five named plus numeric entities; no DTDs.
//! The document becomes a tree of [`Element`]s; errors name file, line and column.
use crate::io::graspdb14::ParseError;

/// Deepest element nesting accepted (EAF needs 5).
const MAX_DEPTH: usize = 64;

/// One element.
#[derive(Debug)]
pub struct Element {
    /// Tag name.
    pub name: String,
    /// Attributes in document order, values decoded.
    pub attrs: Vec<(String, String)>,
    /// Child elements in document order.
    pub children: Vec<Element>,
    /// Concatenated text content directly inside this element.
    pub text: String,
    /// 1-based line of the start tag.
    pub line: usize,
}

impl Element {
    /// The value of attribute `name`, if present.
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| k == name).map(|(_, v)| v.as_str())
    }
    /// The child elements named `name`, in order.
    pub fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
}

/// Escapes text or an attribute value: `& < > " '` and the line-break and tab characters
/// (so XML's attribute and `\r` normalisation cannot change them).
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            '\t' => out.push_str("&#9;"),
            _ => out.push(c),
        }
    }
    out
}

struct Reader<'a> {
    file: &'a str,
    s: &'a str,
    pos: usize,
    /// (byte offset, line number there): a cache so line numbers cost O(n) in total.
    mark: std::cell::Cell<(usize, usize)>,
}

impl<'a> Reader<'a> {
    fn here(&self, with_column: bool) -> (usize, usize) {
        let before = self.s.get(..self.pos).unwrap_or("");
        let (mut at, mut line) = self.mark.get();
        if at > self.pos {
            (at, line) = (0, 1);
        }
        line += self.s.get(at..self.pos).unwrap_or("").matches('\n').count();
        self.mark.set((self.pos, line));
        let col = || before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        (line, if with_column { col() } else { 0 })
    }
    fn fail<T>(&self, m: impl Into<String>) -> Result<T, ParseError> {
        let (line, col) = self.here(true);
        Err(ParseError { file: self.file.to_string(), line: Some(line), message: format!("column {col}: {}", m.into()) })
    }
    fn rest(&self) -> &'a str {
        self.s.get(self.pos..).unwrap_or("")
    }
    fn eat(&mut self, p: &str) -> bool {
        if self.rest().starts_with(p) {
            self.pos += p.len();
            true
        } else {
            false
        }
    }
    fn skip_ws(&mut self) {
        let r = self.rest();
        self.pos += r.len() - r.trim_start().len();
    }
    fn skip_past(&mut self, end: &str, what: &str) -> Result<&'a str, ParseError> {
        match self.rest().find(end) {
            Some(i) => {
                let body = self.rest().get(..i).unwrap_or("");
                self.pos += i + end.len();
                Ok(body)
            }
            None => self.fail(format!("unterminated {what}")),
        }
    }
    fn name(&mut self) -> Result<String, ParseError> {
        let r = self.rest();
        let n = r.find(|c: char| !(c.is_alphanumeric() || matches!(c, '_' | '-' | '.' | ':'))).unwrap_or(r.len());
        if n == 0 {
            return self.fail("expected a name");
        }
        self.pos += n;
        Ok(r.get(..n).unwrap_or("").to_string())
    }
    fn decode(&self, raw: &str) -> Result<String, ParseError> {
        let mut out = String::new();
        let mut rest = raw;
        while let Some(i) = rest.find('&') {
            out.push_str(rest.get(..i).unwrap_or(""));
            let after = rest.get(i + 1..).unwrap_or("");
            let Some(j) = after.find(';') else { return self.fail("'&' without ';' (write &amp;)") };
            let ent = after.get(..j).unwrap_or("");
            let c = match ent {
                "amp" => Some('&'),
                "lt" => Some('<'),
                "gt" => Some('>'),
                "quot" => Some('"'),
                "apos" => Some('\''),
                _ => {
                    let num = if let Some(h) = ent.strip_prefix("#x").or_else(|| ent.strip_prefix("#X")) {
                        u32::from_str_radix(h, 16).ok()
                    } else {
                        ent.strip_prefix('#').and_then(|d| d.parse().ok())
                    };
                    num.and_then(char::from_u32)
                }
            };
            let Some(c) = c else { return self.fail(format!("unknown entity '&{ent};'")) };
            out.push(c);
            rest = after.get(j + 1..).unwrap_or("");
        }
        out.push_str(rest);
        Ok(out)
    }
    /// Skips declarations, comments and white space before or after the root.
    fn misc(&mut self) -> Result<(), ParseError> {
        loop {
            self.skip_ws();
            if self.eat("<?") {
                self.skip_past("?>", "declaration")?;
            } else if self.eat("<!--") {
                self.skip_past("-->", "comment")?;
            } else if self.rest().starts_with("<!") {
                return self.fail("DTDs are not supported");
            } else {
                return Ok(());
            }
        }
    }
    fn element(&mut self, depth: usize) -> Result<Element, ParseError> {
        if depth > MAX_DEPTH {
            return self.fail(format!("elements nested deeper than {MAX_DEPTH}"));
        }
        let line = self.here(false).0;
        if !self.eat("<") {
            return self.fail("expected '<'");
        }
        let name = self.name()?;
        let mut el = Element { name, attrs: Vec::new(), children: Vec::new(), text: String::new(), line };
        loop {
            self.skip_ws();
            if self.eat("/>") {
                return Ok(el);
            }
            if self.eat(">") {
                break;
            }
            let key = self.name()?;
            self.skip_ws();
            if !self.eat("=") {
                return self.fail(format!("attribute '{key}' needs '='"));
            }
            self.skip_ws();
            let quote = if self.eat("\"") { "\"" } else if self.eat("'") { "'" } else { return self.fail("attribute value needs quotes") };
            let raw = self.skip_past(quote, "attribute value")?;
            if raw.contains('<') {
                return self.fail("'<' inside an attribute value");
            }
            let value = self.decode(raw)?;
            if el.attrs.iter().any(|(k, _)| *k == key) {
                return self.fail(format!("attribute '{key}' given twice"));
            }
            el.attrs.push((key, value));
        }
        loop {
            let r = self.rest();
            let i = r.find('<').unwrap_or(r.len());
            if i > 0 {
                let text = self.decode(r.get(..i).unwrap_or(""))?;
                el.text.push_str(&text);
                self.pos += i;
            }
            if self.rest().is_empty() {
                return self.fail(format!("element '{}' from line {line} is not closed", el.name));
            }
            if self.eat("</") {
                let close = self.name()?;
                self.skip_ws();
                if close != el.name || !self.eat(">") {
                    return self.fail(format!("expected '</{}>' closing line {line}", el.name));
                }
                return Ok(el);
            } else if self.eat("<!--") {
                self.skip_past("-->", "comment")?;
            } else if self.eat("<![CDATA[") {
                let body = self.skip_past("]]>", "CDATA section")?;
                el.text.push_str(body);
            } else if self.rest().starts_with("<?") || self.rest().starts_with("<!") {
                return self.fail("unexpected declaration inside an element");
            } else {
                let child = self.element(depth + 1)?;
                el.children.push(child);
            }
        }
    }
}

/// Parses a document into its root element.
pub fn parse(file: &str, text: &str) -> Result<Element, ParseError> {
    let mut r = Reader { file, s: text.strip_prefix('\u{feff}').unwrap_or(text), pos: 0, mark: std::cell::Cell::new((0, 1)) };
    r.misc()?;
    let root = r.element(0)?;
    r.misc()?;
    if !r.rest().is_empty() {
        return r.fail("text after the root element");
    }
    Ok(root)
}
