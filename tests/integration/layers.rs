//! The crate's layers hold: read from its sources, no module imports one of
//! a higher layer, nothing reaches a module through the crate root's
//! re-exports, and no imports go round in a circle (between top-level
//! modules, or between the files of one folder). The layers are the ones
//! the crate docs list (`src/lib.rs`, "Crate layout"); a planted upward
//! import and a planted circle each fail the check.

use std::{
    collections::{BTreeMap, BTreeSet},
    path::Path,
};

/// The layers, from the bottom up: a module may import its own layer's
/// modules and those of the layers below (`src/lib.rs` lists the same).
const LAYERS: [&[&str]; 7] = [
    // The equation, its sanitizing, textures, visibility: imports nothing of the crate.
    &["reference"],
    // Settings: scene-wide lighting, shading, toggles, key bindings, normals,
    // the buffers' capacities, the system sets, how values are written in files.
    &[
        "settings",
        "shading",
        "toggles",
        "input",
        "normals",
        "limits",
        "schedule",
        "file_values",
    ],
    // The lights and the colour-index palette.
    &["light", "palette"],
    // The lights' GPU side: gathering, the light grid, the shared buffers, shadow sources.
    &["render"],
    // The material, its key and its checks.
    &["material"],
    // Scene files and glTF / Bevy interop.
    &["scene", "interop"],
    // The plugin, the gizmos and the tools built on all of it.
    &["lib", "gizmos", "tools"],
];

/// One source file: its module path (`["render", "gather"]`; `[]` for
/// `lib.rs`) and its code without comments, strings and character literals.
struct Source {
    module: Vec<String>,
    code: String,
}

/// The crate's source files (path under `src/`, text), read from `src/`.
pub(crate) fn crate_sources() -> Vec<(String, String)> {
    let root = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/src"));
    let mut files = Vec::new();
    let mut dirs = vec![root.to_path_buf()];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let relative = path.strip_prefix(root).unwrap().to_string_lossy();
                let text = std::fs::read_to_string(&path).unwrap();
                files.push((relative.replace('\\', "/"), text));
            }
        }
    }
    files.sort();
    files
}

/// `text` with comments, string literals and character literals blanked
/// (lifetimes kept), so that only code is searched.
fn code_only(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < chars.len() {
        let rest = &chars[i..];
        if rest.starts_with(&['/', '/']) {
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
        } else if rest.starts_with(&['/', '*']) {
            let mut depth = 0;
            while i < chars.len() {
                if chars[i..].starts_with(&['/', '*']) {
                    depth += 1;
                    i += 2;
                } else if chars[i..].starts_with(&['*', '/']) {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
            out.push(' ');
        } else if chars[i] == 'r' && rest.get(1).is_some_and(|c| *c == '"' || *c == '#') {
            // A raw string: r"..." or r#"..."#.
            let hashes = rest[1..].iter().take_while(|c| **c == '#').count();
            if rest.get(1 + hashes) != Some(&'"') {
                out.push(chars[i]);
                i += 1;
                continue;
            }
            i += 2 + hashes;
            while i < chars.len() {
                if chars[i] == '"' && chars[i + 1..].iter().take(hashes).all(|c| *c == '#') {
                    i += 1 + hashes;
                    break;
                }
                i += 1;
            }
            out.push_str("\"\"");
        } else if chars[i] == '"' {
            i += 1;
            while i < chars.len() && chars[i] != '"' {
                i += if chars[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
            out.push_str("\"\"");
        } else if chars[i] == '\'' {
            // A character literal ('x', '\n', '\u{..}') or a lifetime ('a).
            let end = if rest.get(1) == Some(&'\\') {
                rest.iter().skip(2).position(|c| *c == '\'').map(|p| p + 2)
            } else if rest.get(2) == Some(&'\'') {
                Some(2)
            } else {
                None
            };
            match end {
                Some(end) => {
                    out.push_str("' '");
                    i += end + 1;
                }
                None => {
                    out.push('\'');
                    i += 1;
                }
            }
        } else {
            out.push(chars[i]);
            i += 1;
        }
    }
    out
}

fn parse(files: &[(String, String)]) -> Vec<Source> {
    files
        .iter()
        .map(|(path, text)| {
            let stem = path.trim_end_matches(".rs");
            let mut module: Vec<String> = stem.split('/').map(str::to_string).collect();
            if matches!(module.last().map(String::as_str), Some("mod" | "lib")) {
                module.pop();
            }
            Source {
                module,
                code: code_only(text),
            }
        })
        .collect()
}

/// Every path a use tree or an expression names after `crate::` or
/// `super::` in `code`, as segments from the crate root (the tree
/// `crate::a::{b, c::d}` gives `a::b` and `a::c::d`). `module` is the
/// file's module (a folder's `mod.rs` is the folder's module, so one
/// `super` is its parent either way).
fn crate_paths(code: &str, module: &[String]) -> Vec<Vec<String>> {
    let chars: Vec<char> = code.chars().collect();
    let mut paths = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let at_word_start =
            i == 0 || !(chars[i - 1].is_alphanumeric() || "_:".contains(chars[i - 1]));
        let word = |w: &str| chars[i..].starts_with(&w.chars().collect::<Vec<_>>());
        if at_word_start && (word("crate::") || word("super::")) {
            let mut base: Vec<String> = Vec::new();
            let mut j = i;
            if word("crate::") {
                j += "crate::".len();
            } else {
                base = module.to_vec();
                loop {
                    if !chars[j..].starts_with(&['s', 'u', 'p', 'e', 'r', ':', ':']) {
                        break;
                    }
                    base.pop();
                    j += "super::".len();
                }
            }
            let (tree, end) = use_tree(&chars, j);
            for path in tree {
                let mut full = base.clone();
                full.extend(path);
                paths.push(full);
            }
            i = end.max(i + 1);
        } else {
            i += 1;
        }
    }
    paths
}

/// The paths of the use tree (or expression path) starting at `chars[i]`,
/// and where it ends.
fn use_tree(chars: &[char], mut i: usize) -> (Vec<Vec<String>>, usize) {
    let mut prefix: Vec<String> = Vec::new();
    loop {
        while chars.get(i).is_some_and(|c| c.is_whitespace()) {
            i += 1;
        }
        if chars.get(i) == Some(&'{') {
            i += 1;
            let mut all = Vec::new();
            loop {
                while chars.get(i).is_some_and(|c| c.is_whitespace() || *c == ',') {
                    i += 1;
                }
                match chars.get(i) {
                    None => return (all, i),
                    Some('}') => return (all, i + 1),
                    _ => {}
                }
                let start = i;
                let (inner, end) = use_tree(chars, i);
                for path in inner {
                    let mut full = prefix.clone();
                    full.extend(path);
                    all.push(full);
                }
                i = end.max(start + 1);
                // Skip an `as` rename and anything else up to the next item.
                while chars.get(i).is_some_and(|c| !",}".contains(*c)) {
                    i += 1;
                }
            }
        }
        let start = i;
        while chars
            .get(i)
            .is_some_and(|c| c.is_alphanumeric() || *c == '_' || *c == '*')
        {
            i += 1;
        }
        let segment: String = chars[start..i].iter().collect();
        if segment.is_empty() {
            return (vec![prefix], i);
        }
        prefix.push(segment);
        if chars[i..].starts_with(&[':', ':']) {
            i += 2;
        } else {
            return (vec![prefix], i);
        }
    }
}

/// The layer of the top-level module `top` (`"lib"` for the crate root).
fn layer_of(top: &str) -> Option<usize> {
    LAYERS.iter().position(|layer| layer.contains(&top))
}

/// The longest module of `modules` that `path` starts with.
fn target_module<'a>(path: &[String], modules: &'a BTreeSet<Vec<String>>) -> &'a [String] {
    (0..=path.len())
        .rev()
        .find_map(|n| modules.get(&path[..n]))
        .map(Vec::as_slice)
        .unwrap_or(&[])
}

/// The names `lib.rs` itself defines (the plugins, `DEFAULT_MAX_LIGHTS`):
/// the top layer imports them from the root, where they live; a lower
/// layer importing one imports the top layer.
fn root_items(sources: &[Source]) -> BTreeSet<String> {
    let lib = sources.iter().find(|s| s.module.is_empty()).unwrap();
    let words: Vec<&str> = lib
        .code
        .split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .collect();
    words
        .windows(2)
        .filter(|w| {
            matches!(
                w[0],
                "struct" | "enum" | "fn" | "const" | "static" | "trait" | "type"
            )
        })
        .map(|w| w[1].to_string())
        .collect()
}

/// What breaks the layers in `files` (path, text): imports from a higher
/// layer, imports through the crate root's re-exports, modules in no
/// layer, and circles; empty when they hold.
fn layer_problems(files: &[(String, String)]) -> Vec<String> {
    let sources = parse(files);
    let modules: BTreeSet<Vec<String>> = sources.iter().map(|s| s.module.clone()).collect();
    let root_items = root_items(&sources);
    let mut problems = Vec::new();
    // Edges between top-level modules, and between sibling files.
    let mut top_edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut file_edges: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    for source in &sources {
        let from_top = source
            .module
            .first()
            .cloned()
            .unwrap_or_else(|| "lib".into());
        let Some(from_layer) = layer_of(&from_top) else {
            problems.push(format!(
                "module `{from_top}` is in no layer (add it to LAYERS and the crate docs)"
            ));
            continue;
        };
        for path in crate_paths(&source.code, &source.module) {
            let target = target_module(&path, &modules);
            let to_top = target.first().cloned().unwrap_or_else(|| "lib".into());
            let shown = format!("crate::{}", path.join("::"));
            if target.is_empty() && !source.module.is_empty() && !root_items.contains(&path[0]) {
                // `crate::Name` of an item the root re-exports.
                problems.push(format!(
                    "{}: `{shown}` goes through the crate root: import it from the module \
                     that defines it",
                    source.module.join("::")
                ));
                continue;
            }
            let Some(to_layer) = layer_of(&to_top) else {
                continue;
            };
            if to_layer > from_layer {
                problems.push(format!(
                    "{}: `{shown}` imports layer {to_layer} ({to_top}) from layer {from_layer} ({from_top})",
                    source.module.join("::")
                ));
            }
            if to_top != from_top {
                top_edges
                    .entry(from_top.clone())
                    .or_default()
                    .insert(to_top.clone());
            }
            // Siblings: two files of one folder (a folder's `mod.rs` and its
            // children declare and re-export each other by design; the
            // crate's top-level modules are checked above).
            let (from, to) = (&source.module, target);
            if from.len() == to.len()
                && from.len() >= 2
                && from[..from.len() - 1] == to[..to.len() - 1]
                && from.as_slice() != to
            {
                file_edges
                    .entry(from.clone())
                    .or_default()
                    .insert(to.to_vec());
            }
        }
    }
    for circle in circles(&top_edges) {
        problems.push(format!(
            "modules import each other in a circle: {}",
            circle.join(" -> ")
        ));
    }
    for circle in circles(&file_edges) {
        let names: Vec<String> = circle.iter().map(|m| m.join("::")).collect();
        problems.push(format!(
            "files import each other in a circle: {}",
            names.join(" -> ")
        ));
    }
    problems
}

/// One circle through each node that is on one (depth-first search), each
/// as the nodes in order, the first repeated at the end.
fn circles<T: Ord + Clone>(edges: &BTreeMap<T, BTreeSet<T>>) -> Vec<Vec<T>> {
    fn walk<T: Ord + Clone>(
        node: &T,
        edges: &BTreeMap<T, BTreeSet<T>>,
        stack: &mut Vec<T>,
        done: &mut BTreeSet<T>,
        found: &mut Vec<Vec<T>>,
    ) {
        if let Some(at) = stack.iter().position(|n| n == node) {
            let mut circle = stack[at..].to_vec();
            circle.push(node.clone());
            found.push(circle);
            return;
        }
        if done.contains(node) {
            return;
        }
        stack.push(node.clone());
        for next in edges.get(node).into_iter().flatten() {
            walk(next, edges, stack, done, found);
        }
        stack.pop();
        done.insert(node.clone());
    }
    let mut found = Vec::new();
    let mut done = BTreeSet::new();
    for node in edges.keys() {
        walk(node, edges, &mut Vec::new(), &mut done, &mut found);
    }
    found
}

#[test]
fn the_crate_keeps_its_layers() {
    let files = crate_sources();
    assert!(files.len() > 40, "read {} source files", files.len());
    let problems = layer_problems(&files);
    assert!(
        problems.is_empty(),
        "the layers do not hold:\n{}",
        problems.join("\n")
    );
}

/// `files` with `line` added at the end of the file at `path`.
fn planted(files: &[(String, String)], path: &str, line: &str) -> Vec<(String, String)> {
    let mut files = files.to_vec();
    let file = files.iter_mut().find(|(p, _)| p == path).unwrap();
    file.1.push_str(line);
    files
}

/// The problems of `files` that are imports from a higher layer.
fn upward_imports(files: &[(String, String)]) -> Vec<String> {
    let problems = layer_problems(files);
    assert!(!problems.is_empty());
    problems
        .into_iter()
        .filter(|p| p.contains(" imports layer "))
        .collect()
}

#[test]
fn a_planted_upward_import_fails_the_check() {
    let files = crate_sources();
    // The equation (layer 0) importing the scene format (layer 5), in a
    // use tree as the crate writes them.
    let upward = planted(
        &files,
        "reference/mod.rs",
        "\nuse crate::{\n    settings::PhongColorSpace,\n    scene::{format::PhongScene},\n};\n",
    );
    // (An upward import also closes a circle wherever the higher layer
    // imports the lower one, as these do: those are reported too.)
    let problems = upward_imports(&upward);
    assert_eq!(problems.len(), 2, "{problems:#?}");
    assert!(problems[0].contains("reference: `crate::settings::PhongColorSpace` imports layer 1"));
    assert!(problems[1].contains("reference: `crate::scene::format::PhongScene` imports layer 5"));
    // The same through `super::` from a file of the equation's folder, and
    // a path in an expression.
    let relative = planted(
        &files,
        "reference/fog.rs",
        "\nfn planted() { let _ = super::super::material::PhongMaterial::default(); }\n",
    );
    let problems = upward_imports(&relative);
    assert_eq!(problems.len(), 1, "{problems:#?}");
    assert!(
        problems[0]
            .contains("reference::fog: `crate::material::PhongMaterial::default` imports layer 4")
    );
    // Through the root's re-export, and not when in a comment or a string.
    let root = planted(
        &files,
        "light/point.rs",
        "\n// use crate::PhongScene;\nconst _: &str = \"crate::PhongScene\";\nuse crate::PhongScene;\n",
    );
    let problems = layer_problems(&root);
    assert_eq!(problems.len(), 1, "{problems:#?}");
    assert!(problems[0].contains("light::point: `crate::PhongScene` goes through the crate root"));
}

#[test]
fn a_planted_circle_fails_the_check() {
    let files = crate_sources();
    // `input` imports `shading` (one layer): `shading` importing `input`
    // closes a circle.
    let modules = planted(&files, "shading.rs", "\nuse crate::input::PhongAction;\n");
    let problems = layer_problems(&modules);
    assert_eq!(problems.len(), 1, "{problems:#?}");
    // (The circle is reported from wherever the search entered it.)
    assert!(
        problems[0].starts_with("modules import each other in a circle: ")
            && problems[0].contains("input -> shading")
            && problems[0].contains("shading -> input"),
        "{problems:#?}"
    );
    // Two files of the render folder: the shared buffers use the GPU
    // types' header size; the GPU types importing the shared buffers
    // closes a circle.
    let siblings = planted(
        &files,
        "render/gpu_types.rs",
        "\nuse super::shared_buffers::UNIFORM_LIGHTS_BYTES;\n",
    );
    let problems = layer_problems(&siblings);
    assert_eq!(problems.len(), 1, "{problems:#?}");
    assert!(
        problems[0].contains("files import each other in a circle: render::gpu_types -> render::shared_buffers -> render::gpu_types"),
        "{problems:#?}"
    );
}

#[test]
fn the_reader_sees_through_comments_strings_and_trees() {
    // What the check reads, worked out by hand on a made-up file.
    let code = code_only(
        "use crate::{a::{b, c::D}, e as f};\n// crate::x::y\n/* crate::z */ let s = \"crate::w\";\n\
         let c = '\"'; fn g<'a>(x: &'a u8) { super::h::i(); }\n",
    );
    let paths = crate_paths(&code, &["m".into(), "n".into()]);
    let paths: Vec<String> = paths.iter().map(|p| p.join("::")).collect();
    assert_eq!(paths, ["a::b", "a::c::D", "e", "m::h::i"]);
}
