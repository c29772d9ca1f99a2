//! A table of plug-ins by name: what [`crate::selection::RULES`] and
//! [`crate::variation::OPERATORS`] are made of. `B` is the plug-in's builder function.

/// One plug-in as a configuration names it.
pub struct Registration<B> {
    /// The name in configurations, `summary.csv` and run folders.
    pub name: &'static str,
    /// One line for the help and the documentation.
    pub about: &'static str,
    /// Builds the plug-in for one run.
    pub build: B,
}

impl<B> Registration<B> {
    pub const fn new(name: &'static str, about: &'static str, build: B) -> Registration<B> {
        Registration { name, about, build }
    }
}

/// The registered names, in table order.
pub fn names<B>(table: &[Registration<B>]) -> Vec<&'static str> {
    table.iter().map(|r| r.name).collect()
}

/// The plug-in named `name`, or the table's names joined for an error message.
pub fn find<'a, B>(table: &'a [Registration<B>], name: &str) -> Result<&'a B, String> {
    table
        .iter()
        .find(|r| r.name == name)
        .map(|r| &r.build)
        .ok_or_else(|| names(table).join(", "))
}
