//! The package layout of ARCHITECTURE.md, checked against `cargo metadata`: which workspace
//! package may use which, where the heavy crates live, and that a firmware build pulls in
//! code generation and nothing else.

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;
use std::sync::OnceLock;

use serde_json::Value;

use crate::shared::workspace_root;

/// Each workspace package and the workspace packages it may use (normal and build
/// dependencies), as ARCHITECTURE.md's table states them.
const ALLOWED: &[(&str, &[&str])] = &[
    ("fcl-lang", &[]),
    ("fcl-runtime", &[]),
    ("fcl-compiler", &["fcl-lang", "fcl-runtime"]),
    ("fcl-codegen", &["fcl-compiler", "fcl-runtime"]),
    ("fcl-lq", &["fcl-runtime"]),
    (
        "fcl-experiment",
        &[
            "fcl-lang",
            "fcl-runtime",
            "fcl-compiler",
            "fcl-codegen",
            "fcl-lq",
        ],
    ),
    (
        "fcl-tune",
        &[
            "fcl-lang",
            "fcl-runtime",
            "fcl-compiler",
            "fcl-experiment",
            "fcl-lq",
        ],
    ),
    ("fcl-lsp", &["fcl-lang", "fcl-runtime", "fcl-compiler"]),
    (
        "fcl-codegen-bench",
        &["fcl-lang", "fcl-runtime", "fcl-compiler", "fcl-codegen"],
    ),
];

/// Heavy crates and the one workspace package allowed to depend on each directly.
const HEAVY: &[(&str, &str)] = &[
    ("clap", "fcl-cli"),
    ("indicatif", "fcl-cli"),
    ("plotters", "fcl-cli"),
    ("clarabel", "fcl-tune"),
    ("lsp-server", "fcl-lsp"),
];

/// The dependency graph: package name → names of its normal and build dependencies.
struct Graph {
    workspace: BTreeSet<String>,
    edges: BTreeMap<String, BTreeSet<String>>,
}

/// The host's target triple (`rustc -vV`), so that `cargo metadata` resolves only the
/// dependencies this machine builds (and needs no download of other platforms' crates).
fn host_triple() -> String {
    let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
    let output = Command::new(rustc).arg("-vV").output().expect("rustc runs");
    String::from_utf8_lossy(&output.stdout)
        .lines()
        .find_map(|l| l.strip_prefix("host: "))
        .expect("rustc -vV names the host")
        .to_string()
}

/// The graph, read once for all the tests of this module (one `cargo metadata` run).
fn graph() -> &'static Graph {
    static GRAPH: OnceLock<Graph> = OnceLock::new();
    GRAPH.get_or_init(read_graph)
}

fn read_graph() -> Graph {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let host = host_triple();
    let output = Command::new(cargo)
        .current_dir(workspace_root())
        .args(["metadata", "--format-version", "1", "--locked"])
        .args(["--filter-platform", &host])
        .output()
        .expect("cargo metadata runs");
    assert!(
        output.status.success(),
        "cargo metadata failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let meta: Value = serde_json::from_slice(&output.stdout).expect("cargo metadata is JSON");
    let name_of: BTreeMap<&str, &str> = meta["packages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p["id"].as_str().unwrap(), p["name"].as_str().unwrap()))
        .collect();
    let workspace = meta["workspace_members"]
        .as_array()
        .unwrap()
        .iter()
        .map(|id| name_of[id.as_str().unwrap()].to_string())
        .collect();
    let mut edges = BTreeMap::new();
    for node in meta["resolve"]["nodes"].as_array().unwrap() {
        let from = name_of[node["id"].as_str().unwrap()].to_string();
        let deps: BTreeSet<String> = node["deps"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|d| {
                d["dep_kinds"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .any(|k| k["kind"].is_null() || k["kind"] == "build")
            })
            .map(|d| name_of[d["pkg"].as_str().unwrap()].to_string())
            .collect();
        edges.entry(from).or_insert_with(BTreeSet::new).extend(deps);
    }
    Graph { workspace, edges }
}

impl Graph {
    fn deps(&self, package: &str) -> &BTreeSet<String> {
        &self.edges[package]
    }

    /// Every package `package` builds with (normal and build edges, transitively).
    fn closure(&self, package: &str) -> BTreeSet<String> {
        let mut seen = BTreeSet::new();
        let mut stack = vec![package.to_string()];
        while let Some(p) = stack.pop() {
            for d in self.deps(&p) {
                if seen.insert(d.clone()) {
                    stack.push(d.clone());
                }
            }
        }
        seen
    }
}

#[test]
fn library_packages_use_only_the_packages_architecture_md_allows() {
    let g = graph();
    for (package, allowed) in ALLOWED {
        let used: BTreeSet<&str> = g
            .deps(package)
            .iter()
            .filter(|d| g.workspace.contains(*d))
            .map(String::as_str)
            .collect();
        let extra: Vec<&&str> = used.iter().filter(|d| !allowed.contains(d)).collect();
        assert!(extra.is_empty(), "{package} uses {extra:?}, not allowed");
    }
}

#[test]
fn each_heavy_crate_has_one_workspace_user() {
    let g = graph();
    for (krate, owner) in HEAVY {
        let users: Vec<&String> = g
            .workspace
            .iter()
            .filter(|p| g.deps(p).contains(*krate))
            .collect();
        assert_eq!(users, [owner], "direct users of {krate}");
    }
    assert!(
        !g.edges.contains_key("faer"),
        "faer is back; the workspace has one Lyapunov solver (fcl_runtime::analysis)"
    );
}

#[test]
fn the_firmware_example_builds_without_solvers_plots_or_the_command_line() {
    let g = graph();
    let closure = g.closure("fcl-firmware-controller");
    assert!(closure.contains("fcl-codegen"), "{closure:?}");
    for krate in [
        "clarabel",
        "faer",
        "plotters",
        "clap",
        "indicatif",
        "fcl-tune",
        "fcl-cli",
        "fcl-lsp",
    ] {
        assert!(
            !closure.contains(krate),
            "the firmware example pulls in {krate}"
        );
    }
}
