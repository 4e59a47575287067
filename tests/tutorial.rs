//! The tutorial's code runs, and `docs/tutorial.md` shows all of `examples/tutorial.rs` in order:
//! its Rust blocks, put one after the other, are that file below its opening `//!` lines, so
//! every block on the page compiles as shown, with the page's own `use` lines.

#[path = "../examples/tutorial.rs"]
#[allow(dead_code)]
mod tutorial;

#[test]
fn tutorial_example_runs() {
    tutorial::main().unwrap();
}

#[test]
fn the_tutorial_page_is_the_example_file() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let page = std::fs::read_to_string(root.join("docs/tutorial.md")).unwrap();
    let file = std::fs::read_to_string(root.join("examples/tutorial.rs")).unwrap();
    let squash = |s: &str| s.split_whitespace().collect::<Vec<_>>().join(" ");
    let code: Vec<&str> = file.lines().skip_while(|l| l.starts_with("//!")).collect();
    let blocks: Vec<&str> = page.split("```rust").skip(1).map(|b| b.split("```").next().unwrap()).collect();
    assert!(blocks.len() >= 7, "the page has {} Rust blocks", blocks.len());
    assert!(blocks[0].trim_start().starts_with("use "), "the first block shows the imports");
    let (page_code, file_code) = (squash(&blocks.concat()), squash(&code.join("\n")));
    if page_code != file_code {
        let at = page_code.chars().zip(file_code.chars()).take_while(|(a, b)| a == b).count();
        let show = |s: &str| s.chars().skip(at.saturating_sub(80)).take(200).collect::<String>();
        panic!(
            "docs/tutorial.md differs from examples/tutorial.rs:\n page: …{}\n file: …{}",
            show(&page_code),
            show(&file_code)
        );
    }
}
