//! The tutorials' code runs, and each page shows all of its example file in order
//! (`docs/tutorial.md` of `examples/tutorial.rs`, `docs/tutorial-arm.md` of
//! `examples/tutorial_arm.rs`): its Rust blocks, put one after the other, are that file below its
//! opening `//!` lines, so every block on a page compiles as shown, with the page's own `use` lines.

#[path = "../examples/tutorial.rs"]
#[allow(dead_code)]
mod tutorial;

#[test]
fn tutorial_example_runs() {
    tutorial::main().unwrap();
}

/// Checks that the Rust blocks of `page`, put one after the other, are `file` below its opening
/// `//!` lines (whitespace aside), and that there are at least `min_blocks`, the first one the
/// imports.
fn assert_page_is_file(page: &str, file: &str, min_blocks: usize) {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join(page)).unwrap();
    let source = std::fs::read_to_string(root.join(file)).unwrap();
    let squash = |s: &str| s.split_whitespace().collect::<Vec<_>>().join(" ");
    let code: Vec<&str> = source.lines().skip_while(|l| l.starts_with("//!")).collect();
    let blocks: Vec<&str> = text.split("```rust").skip(1).map(|b| b.split("```").next().unwrap()).collect();
    assert!(blocks.len() >= min_blocks, "{page} has {} Rust blocks", blocks.len());
    assert!(blocks[0].trim_start().starts_with("use "), "the first block of {page} shows the imports");
    let (page_code, file_code) = (squash(&blocks.concat()), squash(&code.join("\n")));
    if page_code != file_code {
        let at = page_code.chars().zip(file_code.chars()).take_while(|(a, b)| a == b).count();
        let show = |s: &str| s.chars().skip(at.saturating_sub(80)).take(200).collect::<String>();
        panic!("{page} differs from {file}:\n page: …{}\n file: …{}", show(&page_code), show(&file_code));
    }
}

#[test]
fn the_tutorial_page_is_the_example_file() {
    assert_page_is_file("docs/tutorial.md", "examples/tutorial.rs", 7);
}

#[test]
fn the_arm_tutorial_page_is_the_example_file() {
    assert_page_is_file("docs/tutorial-arm.md", "examples/tutorial_arm.rs", 6);
}

#[path = "../examples/tutorial_arm.rs"]
#[allow(dead_code)]
mod tutorial_arm;

#[test]
fn tutorial_arm_reaches_its_target() {
    let (target, reached) = tutorial_arm::reach().unwrap();
    assert!((reached - target).norm() < 1e-3, "gripper {reached:?}, target {target:?}");
}
