//! A parameter's value in a run, typed once: its spelling (as `summary.csv` writes it and
//! the tables show it) and, when the spelling is a number, that number. Every table, figure
//! and comparison orders values by [`Value`]'s one ordering: numbers ascending (equal
//! numbers by spelling, `0.1` before `0.10`), then names alphabetically.

use std::cmp::Ordering;
use std::fmt;

/// A value of a parameter ([`super::Parameter`]).
#[derive(Debug, Clone)]
pub struct Value {
    text: String,
    /// The number the text spells, when it spells a finite one.
    number: Option<f64>,
}

impl Value {
    /// The value spelled `text`: a number when it parses as a finite one, a name otherwise.
    pub fn new(text: impl Into<String>) -> Value {
        let text = text.into();
        let number = text.trim().parse::<f64>().ok().filter(|x| x.is_finite());
        Value { text, number }
    }

    /// The spelling.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The number, for a numeric value.
    pub fn number(&self) -> Option<f64> {
        self.number
    }
}

impl From<&str> for Value {
    fn from(text: &str) -> Value {
        Value::new(text)
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // `pad`, so that widths and alignments in format strings apply.
        f.pad(&self.text)
    }
}

impl PartialEq<str> for Value {
    fn eq(&self, other: &str) -> bool {
        self.text == other
    }
}

impl PartialEq<&str> for Value {
    fn eq(&self, other: &&str) -> bool {
        self.text == *other
    }
}

impl PartialEq<String> for Value {
    fn eq(&self, other: &String) -> bool {
        &self.text == other
    }
}

// Equal values have equal spellings (the number follows from the spelling), so equality
// by text agrees with the ordering below.
impl PartialEq for Value {
    fn eq(&self, other: &Value) -> bool {
        self.text == other.text
    }
}

impl Eq for Value {}

impl std::hash::Hash for Value {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.text.hash(state);
    }
}

impl Ord for Value {
    fn cmp(&self, other: &Value) -> Ordering {
        match (self.number, other.number) {
            (Some(x), Some(y)) => x.total_cmp(&y).then_with(|| self.text.cmp(&other.text)),
            (Some(_), None) => Ordering::Less,
            (None, Some(_)) => Ordering::Greater,
            (None, None) => self.text.cmp(&other.text),
        }
    }
}

impl PartialOrd for Value {
    fn partial_cmp(&self, other: &Value) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The distinct values among `values`, in the one order.
pub fn in_order<I: IntoIterator<Item = Value>>(values: I) -> Vec<Value> {
    let set: std::collections::BTreeSet<Value> = values.into_iter().collect();
    set.into_iter().collect()
}

/// Two spellings of one number among the distinct values `ordered` (of [`in_order`]), as
/// `0.05` and `0.050`: each would be a value of its own, splitting one group's runs in two.
pub fn two_spellings(ordered: &[Value]) -> Option<(&Value, &Value)> {
    ordered
        .windows(2)
        .find(|w| w[0].number.is_some() && w[0].number == w[1].number)
        .map(|w| (&w[0], &w[1]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_spellings_of_one_number_are_found() {
        let of = |texts: &[&str]| in_order(texts.iter().map(|t| Value::new(*t)));
        let values = of(&["0.1", "0.05", "x", "0.050"]);
        let (a, b) = two_spellings(&values).unwrap();
        assert_eq!((a.text(), b.text()), ("0.05", "0.050"));
        assert!(two_spellings(&of(&["0.05", "0.1", "5e-2x"])).is_none());
        assert!(two_spellings(&of(&["a", "b"])).is_none());
    }

    fn sorted(texts: &[&str]) -> Vec<String> {
        in_order(texts.iter().map(|t| Value::new(*t)))
            .iter()
            .map(|v| v.text().to_string())
            .collect()
    }

    #[test]
    fn numbers_come_in_numeric_order_and_names_after_them() {
        assert_eq!(
            sorted(&["0.8", "0.05", "some-soft", "0.4", "all-hard", "0.10", "0.1"]),
            ["0.05", "0.1", "0.10", "0.4", "0.8", "all-hard", "some-soft"]
        );
        // Text order would put 10 before 5 and 9.
        assert_eq!(sorted(&["9", "10", "5"]), ["5", "9", "10"]);
        // Not finite is not a number.
        assert_eq!(sorted(&["NaN", "2", "inf"]), ["2", "NaN", "inf"]);
    }

    #[test]
    fn equal_spellings_are_one_value_and_the_ordering_agrees() {
        assert_eq!(
            sorted(&["0.4", "0.4", "robot3", "robot3"]),
            ["0.4", "robot3"]
        );
        let (a, b) = (Value::new("0.1"), Value::new("0.10"));
        assert_ne!(a, b);
        assert_eq!(a.number(), b.number());
        assert_eq!(a.cmp(&b), Ordering::Less);
        assert_eq!(a.cmp(&a.clone()), Ordering::Equal);
        assert!(Value::new("robot2") == "robot2");
    }
}
