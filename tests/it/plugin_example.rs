//! docs/extending.md's worked example of adding a variation operator is the shipped `cauchy`
//! operator: the page must show its file and its registration line exactly as they
//! are in `src/`, so a reader copying them gets code that compiles today.

fn read(path: &str) -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/").to_string() + path)
        .unwrap_or_else(|e| panic!("{path}: {e}"))
}

#[test]
fn the_readme_shows_the_cauchy_operator_as_it_is_in_src() {
    let readme = read("docs/extending.md");
    let file = read("src/variation/cauchy.rs");
    let block = format!("```rust\n// src/variation/cauchy.rs\n{file}```\n");
    assert!(
        readme.contains(&block),
        "docs/extending.md's copy of src/variation/cauchy.rs differs from the file"
    );
    let registry = read("src/variation/mod.rs");
    let line = registry
        .lines()
        .find(|l| l.contains("Registration::new(\"cauchy\""))
        .expect("cauchy is registered");
    assert!(
        readme.contains(&format!("```rust\n{line}\n```")),
        "docs/extending.md's registration line differs from src/variation/mod.rs: {line}"
    );
    assert!(registry.contains("pub mod cauchy;"));
}
