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

/// The top-level modules of `src` (a file `m.rs` or a folder `m/`) and, for each, the other
/// modules its code (not its comments) names as `crate::m` or `use crate::{m, ...}`.
fn module_graph(src: &std::path::Path) -> std::collections::BTreeMap<String, Vec<String>> {
    let mut texts: std::collections::BTreeMap<String, String> = Default::default();
    for entry in std::fs::read_dir(src).unwrap() {
        let p = entry.unwrap().path();
        let name = p.file_stem().unwrap().to_string_lossy().into_owned();
        if name == "lib" {
            continue;
        }
        let files: Vec<PathBuf> = if p.is_dir() {
            std::fs::read_dir(&p)
                .unwrap()
                .map(|e| e.unwrap().path())
                .filter(|f| f.extension().is_some_and(|x| x == "rs"))
                .collect()
        } else {
            vec![p.clone()]
        };
        let text = texts.entry(name).or_default();
        for f in files {
            for line in std::fs::read_to_string(f).unwrap().lines() {
                if !line.trim_start().starts_with("//") {
                    text.push_str(line);
                    text.push('\n');
                }
            }
        }
    }
    let names: Vec<String> = texts.keys().cloned().collect();
    texts
        .iter()
        .map(|(m, text)| {
            let deps = names
                .iter()
                .filter(|d| *d != m)
                .filter(|d| {
                    let pat = format!("crate::{d}");
                    text.match_indices(&pat).any(|(i, _)| {
                        !text[i + pat.len()..]
                            .starts_with(|c: char| c.is_alphanumeric() || c == '_')
                    }) || text.contains(&format!("use crate::{{{d}"))
                })
                .cloned()
                .collect();
            (m.clone(), deps)
        })
        .collect()
}

/// A cycle in `graph`, if it has one (depth-first search).
fn find_cycle(graph: &std::collections::BTreeMap<String, Vec<String>>) -> Option<Vec<String>> {
    fn visit(
        m: &str,
        graph: &std::collections::BTreeMap<String, Vec<String>>,
        path: &mut Vec<String>,
        done: &mut std::collections::BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(i) = path.iter().position(|p| p == m) {
            let mut cycle = path[i..].to_vec();
            cycle.push(m.to_owned());
            return Some(cycle);
        }
        if done.contains(m) {
            return None;
        }
        path.push(m.to_owned());
        for d in graph.get(m).into_iter().flatten() {
            if let Some(c) = visit(d, graph, path, done) {
                return Some(c);
            }
        }
        path.pop();
        done.insert(m.to_owned());
        None
    }
    let mut done = Default::default();
    graph
        .keys()
        .find_map(|m| visit(m, graph, &mut Vec::new(), &mut done))
}

/// Issue 17: the simulator's modules depend on each other one way only (the executor on the
/// faults, the faults never on the executor, ...), so each can be read and tested from the
/// bottom up.
#[test]
fn the_simulator_modules_have_no_dependency_cycle() {
    let graph = module_graph(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src"));
    assert!(graph.len() > 20 && graph["executor"].contains(&"scenario".to_owned()));
    if let Some(cycle) = find_cycle(&graph) {
        panic!("module cycle: {}", cycle.join(" -> "));
    }
}

/// The cycle check can fail.
#[test]
fn the_cycle_check_finds_a_cycle() {
    let g = |edges: &[(&str, &str)]| {
        let mut graph: std::collections::BTreeMap<String, Vec<String>> = Default::default();
        for (a, b) in edges {
            graph.entry((*a).into()).or_default().push((*b).into());
            graph.entry((*b).into()).or_default();
        }
        graph
    };
    assert_eq!(
        find_cycle(&g(&[("executor", "faults"), ("faults", "executor")])),
        Some(vec!["executor".into(), "faults".into(), "executor".into()])
    );
    assert_eq!(find_cycle(&g(&[("a", "b"), ("b", "c"), ("a", "c")])), None);
}
