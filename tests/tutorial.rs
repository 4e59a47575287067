//! The tutorial's code runs, and every Rust block of `docs/tutorial.md` is a verbatim excerpt of
//! `examples/tutorial.rs` (so the page cannot drift from code that compiles).

#[path = "../examples/tutorial.rs"]
#[allow(dead_code)]
mod tutorial;

#[test]
fn tutorial_example_runs() {
    tutorial::main().unwrap();
}

#[test]
fn tutorial_page_quotes_the_example_verbatim() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let page = std::fs::read_to_string(root.join("docs/tutorial.md")).unwrap();
    let code = std::fs::read_to_string(root.join("examples/tutorial.rs")).unwrap();
    let squash = |s: &str| s.split_whitespace().collect::<Vec<_>>().join(" ");
    let code = squash(&code);
    let blocks: Vec<&str> = page.split("```rust").skip(1).map(|b| b.split("```").next().unwrap()).collect();
    assert!(blocks.len() >= 5);
    for b in blocks {
        assert!(code.contains(&squash(b)), "docs/tutorial.md block not found in examples/tutorial.rs:\n{b}");
    }
}
