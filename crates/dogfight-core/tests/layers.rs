//! The crate's import graph, read from src/: the base layer (players, flight conditions,
//! pairs, errors, parameters, the game's terminal conditions, the models and the numerical
//! kernels) imports nothing from the layer of problems, solvers, strategies and studies built
//! on it, and has no import cycle; `game` and `model` in particular do not import each other
//! both ways.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The base layer, below the solvers.
const BASE: [&str; 13] = [
    "ad", "error", "flight", "game", "geom", "linalg", "model", "ode", "pair", "params", "player",
    "quartic", "rng",
];

/// The top-level module of each `crate::NAME` reached from `root`'s files, per top-level
/// module (comments and `#[cfg(test)]` modules left out; the crate root's re-exports of single
/// items resolved to their modules).
fn graph(root: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let lib = std::fs::read_to_string(root.join("lib.rs")).unwrap();
    let mut reexport = BTreeMap::new();
    for line in lib.lines().filter(|l| l.starts_with("pub use ")) {
        let rest = line.trim_start_matches("pub use ").trim_end_matches(';');
        let (module, items) = rest.split_once("::").unwrap();
        for item in items.split([',', '{', '}', ' ']).filter(|s| !s.is_empty()) {
            reexport.insert(item.to_string(), module.to_string());
        }
    }
    let modules: BTreeSet<String> = std::fs::read_dir(root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter_map(|p| {
            let name = p.file_stem()?.to_str()?.to_string();
            (p.is_dir() || p.extension()? == "rs").then_some(name)
        })
        .filter(|n| n != "lib")
        .collect();
    let mut g = BTreeMap::new();
    for m in &modules {
        let mut deps = BTreeSet::new();
        let mut files = vec![];
        let (file, dir) = (root.join(format!("{m}.rs")), root.join(m));
        if file.exists() {
            files.push(file);
        }
        let mut stack = vec![dir];
        while let Some(d) = stack.pop() {
            let Ok(rd) = std::fs::read_dir(&d) else {
                continue;
            };
            for e in rd {
                let p = e.unwrap().path();
                if p.is_dir() {
                    stack.push(p);
                } else if p.extension().is_some_and(|x| x == "rs") {
                    files.push(p);
                }
            }
        }
        for f in files {
            let src = std::fs::read_to_string(&f).unwrap();
            let src = src.split("#[cfg(test)]").next().unwrap();
            for line in src.lines().filter(|l| !l.trim_start().starts_with("//")) {
                for (i, _) in line.match_indices("crate::") {
                    let name: String = line[i + 7..]
                        .chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '_')
                        .collect();
                    let target = reexport.get(&name).cloned().unwrap_or(name);
                    if modules.contains(&target) && &target != m {
                        deps.insert(target);
                    }
                }
            }
        }
        g.insert(m.clone(), deps);
    }
    g
}

#[test]
fn the_base_layer_imports_nothing_above_it_and_has_no_cycle() {
    let g = graph(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"));
    for m in BASE {
        let deps = &g[m];
        let above: Vec<_> = deps
            .iter()
            .filter(|d| !BASE.contains(&d.as_str()))
            .collect();
        assert!(
            above.is_empty(),
            "{m} imports {above:?} from above the base layer"
        );
    }
    // No cycle: the base layer can be ordered so that each module imports only earlier ones.
    let mut placed: BTreeSet<&str> = BTreeSet::new();
    while placed.len() < BASE.len() {
        let next = BASE
            .iter()
            .find(|m| !placed.contains(**m) && g[**m].iter().all(|d| placed.contains(d.as_str())));
        match next {
            Some(m) => {
                placed.insert(m);
            }
            None => {
                let rest: BTreeMap<_, _> = BASE
                    .iter()
                    .filter(|m| !placed.contains(**m))
                    .map(|m| (*m, &g[*m]))
                    .collect();
                panic!("import cycle among {rest:?}");
            }
        }
    }
    // The graph is read at all: the models import the player, the game imports the flight.
    assert!(g["model"].contains("player") && g["game"].contains("flight"));
    assert!(!g["game"].contains("model") && !g["error"].contains("game"));
}

/// The modules ordered so that each imports only earlier ones, or the cycle that prevents it.
fn order(g: &BTreeMap<String, BTreeSet<String>>) -> Result<Vec<String>, String> {
    let mut placed: Vec<String> = vec![];
    while placed.len() < g.len() {
        let next = g
            .iter()
            .find(|(m, deps)| !placed.contains(m) && deps.iter().all(|d| placed.contains(d)));
        match next {
            Some((m, _)) => placed.push(m.clone()),
            None => {
                let rest: BTreeMap<_, _> = g.iter().filter(|(m, _)| !placed.contains(m)).collect();
                return Err(format!("import cycle among {rest:?}"));
            }
        }
    }
    Ok(placed)
}

#[test]
fn the_whole_crate_has_no_import_cycle_and_strategies_sit_below_the_solvers() {
    let g = graph(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"));
    let placed = order(&g).unwrap_or_else(|e| panic!("{e}"));
    let at = |m: &str| placed.iter().position(|p| p == m).unwrap();
    // The strategy trait and the closed-form laws are below the solvers that play them; the
    // laws built on solvers (optimal, open loop) are in solve, the escape law in kind.
    for upper in [
        "solve", "kind", "study", "sweep", "episode", "registry", "problem",
    ] {
        assert!(
            !g["strategy"].contains(upper),
            "strategy imports {upper}: {:?}",
            g["strategy"]
        );
    }
    assert!(at("strategy") < at("solve") && at("solve") < at("kind") && at("kind") < at("study"));
    // The ordering test can fail: a cycle is reported.
    let mut cyclic = g.clone();
    cyclic.get_mut("geom").unwrap().insert("study".into());
    assert!(order(&cyclic).is_err());
}
