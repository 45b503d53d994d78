//! ARCHITECTURE.md stays true to the workspace: every member crate is named there, with its
//! count of crates.

use std::path::PathBuf;

#[test]
fn every_workspace_member_is_named_in_architecture_md() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let manifest: toml::Table = std::fs::read_to_string(root.join("Cargo.toml"))
        .unwrap()
        .parse()
        .unwrap();
    let members: Vec<String> = manifest["workspace"]["members"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m.as_str().unwrap().to_owned())
        .collect();
    let doc = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
    for m in &members {
        assert!(
            doc.contains(&format!("`{m}`")),
            "ARCHITECTURE.md does not name the workspace member `{m}`"
        );
    }
    let words = [
        "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
    ];
    let count = words[members.len() - 1];
    assert!(
        doc.contains(&format!("workspace of {count} crates")),
        "ARCHITECTURE.md should say \"workspace of {count} crates\""
    );
}
