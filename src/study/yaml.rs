//! A YAML document as a tree whose every node and key carries its line and column, so that
//! the study reader can point at the exact place of a bad value.

use super::error::Span;
use serde::de::{self, Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_saphyr::Spanned;

#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    pub span: Span,
    pub kind: NodeKind,
}

#[derive(Debug, Clone, PartialEq)]
pub enum NodeKind {
    Null,
    Bool(bool),
    Int(i64),
    Float(f64),
    Str(String),
    List(Vec<Node>),
    Map(Vec<(Key, Node)>),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Key {
    pub name: String,
    pub span: Span,
}

fn span(loc: &serde_saphyr::Location) -> Span {
    Span { line: loc.line(), column: loc.column() }
}

impl NodeKind {
    /// What the node is, for "expected X, found Y" messages.
    pub fn describe(&self) -> String {
        match self {
            NodeKind::Null => "nothing".into(),
            NodeKind::Bool(b) => format!("the boolean {b}"),
            NodeKind::Int(i) => format!("the integer {i}"),
            NodeKind::Float(f) => format!("the number {f}"),
            NodeKind::Str(s) => format!("the text `{s}`"),
            NodeKind::List(_) => "a list".into(),
            NodeKind::Map(_) => "a map".into(),
        }
    }
}

impl<'de> Deserialize<'de> for Node {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = Spanned::<NodeKind>::deserialize(d)?;
        Ok(Node { span: span(&s.referenced), kind: s.value })
    }
}

impl<'de> Deserialize<'de> for NodeKind {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(KindVisitor)
    }
}

struct KindVisitor;

impl<'de> Visitor<'de> for KindVisitor {
    type Value = NodeKind;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a YAML value")
    }
    fn visit_unit<E>(self) -> Result<NodeKind, E> {
        Ok(NodeKind::Null)
    }
    fn visit_none<E>(self) -> Result<NodeKind, E> {
        Ok(NodeKind::Null)
    }
    fn visit_bool<E>(self, v: bool) -> Result<NodeKind, E> {
        Ok(NodeKind::Bool(v))
    }
    fn visit_i64<E>(self, v: i64) -> Result<NodeKind, E> {
        Ok(NodeKind::Int(v))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<NodeKind, E> {
        i64::try_from(v).map(NodeKind::Int).map_err(|_| E::custom(format!("integer {v} is too large")))
    }
    fn visit_f64<E>(self, v: f64) -> Result<NodeKind, E> {
        Ok(NodeKind::Float(v))
    }
    fn visit_str<E>(self, v: &str) -> Result<NodeKind, E> {
        Ok(NodeKind::Str(v.to_string()))
    }
    fn visit_string<E>(self, v: String) -> Result<NodeKind, E> {
        Ok(NodeKind::Str(v))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<NodeKind, A::Error> {
        let mut items = Vec::new();
        while let Some(n) = seq.next_element::<Node>()? {
            items.push(n);
        }
        Ok(NodeKind::List(items))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<NodeKind, A::Error> {
        let mut entries = Vec::new();
        while let Some(k) = map.next_key::<Spanned<String>>()? {
            let v = map.next_value::<Node>()?;
            entries.push((Key { name: k.value, span: span(&k.referenced) }, v));
        }
        Ok(NodeKind::Map(entries))
    }
}

/// Parses a YAML document; the error message carries line, column and a source snippet.
pub fn parse(text: &str) -> Result<Node, String> {
    serde_saphyr::from_str::<Node>(text).map_err(|e| tidy(&e.to_string()))
}

/// The parser's message as the study reader's: `line L, column C: YAML syntax: ...` and the
/// snippet, without the parser's own `error:` prefix, its `<input>` pointer line and its hint
/// about options of the parser (duplicate keys are simply not allowed in a study).
fn tidy(message: &str) -> String {
    const HINT: &str = ", set DuplicateKeyPolicy in Options if acceptable";
    let mut lines = message.lines();
    let first = lines.next().unwrap_or("").trim_start_matches("error: ").replace(HINT, "");
    let first = match first.strip_prefix("line ").and_then(|rest| rest.split_once(" column ")) {
        Some((line, rest)) => match rest.split_once(": ") {
            Some((column, what)) => format!("line {line}, column {column}: YAML syntax: {what}"),
            None => first.clone(),
        },
        None => first.clone(),
    };
    let snippet: Vec<String> =
        lines.filter(|l| !l.trim_start().starts_with("--> <input>")).map(|l| l.replace(HINT, "")).collect();
    if snippet.iter().all(|l| l.trim().is_empty()) { first } else { format!("{first}\n{}", snippet.join("\n")) }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Syntax errors read like the study reader's own: located, once, without parser hints.
    #[test]
    fn syntax_errors_are_located_once() {
        let e = parse("study: a\nbase:\n  pads: {stiffness: [1, }\n").unwrap_err();
        assert!(e.starts_with("line 3, column 21: YAML syntax: mismatched bracket"), "{e}");
        assert!(!e.contains("error:") && !e.contains("<input>"), "{e}");
        let e = parse("study: a\nstudy: b\n").unwrap_err();
        assert!(e.starts_with("line 2, column 1: YAML syntax: duplicate mapping key: study"), "{e}");
        assert!(!e.contains("DuplicateKeyPolicy"), "{e}");
    }

    #[test]
    fn nodes_and_keys_carry_their_location() {
        let doc = parse("a: 1\nb:\n  c: 40 kN/mm\n  d: [1, 2.5]\n").unwrap();
        let NodeKind::Map(top) = &doc.kind else { panic!("{doc:?}") };
        assert_eq!(top[0].0.name, "a");
        assert_eq!(top[0].1.kind, NodeKind::Int(1));
        assert_eq!(top[1].0.span.line, 2);
        let NodeKind::Map(b) = &top[1].1.kind else { panic!() };
        assert_eq!(b[0].1.kind, NodeKind::Str("40 kN/mm".into()));
        assert_eq!((b[0].1.span.line, b[0].1.span.column), (3, 6));
        let NodeKind::List(d) = &b[1].1.kind else { panic!() };
        assert_eq!(d[1].kind, NodeKind::Float(2.5));
    }
}
