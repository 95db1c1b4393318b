//! The documentation holds together: every relative link and image in README.md and
//! docs/*.md points at a file that exists, every `#anchor` at a heading that exists (by
//! GitHub's slug rule), README.md stays a short front door, and every page of docs/ is
//! reachable from it.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The README's length limit: a front door, the rest lives in docs/.
const README_MAX_LINES: usize = 150;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The lines of a markdown text outside its fenced code blocks (the fences dropped too).
fn outside_fences(text: &str) -> impl Iterator<Item = &str> {
    let mut fenced = false;
    text.lines().filter(move |line| {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            return false;
        }
        !fenced
    })
}

/// The lines of a markdown text outside fenced code blocks, with inline code spans removed
/// (a link or heading inside code is text, not markup).
fn prose_lines(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for line in outside_fences(text) {
        let mut kept = String::new();
        let mut in_code = false;
        for c in line.chars() {
            if c == '`' {
                in_code = !in_code;
            } else if !in_code {
                kept.push(c);
            }
        }
        out.push(kept);
    }
    out
}

/// GitHub's anchor of a heading: lowercase, punctuation dropped except `-` and `_`,
/// spaces turned into `-`.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            '-' | '_' => Some(c),
            c if c.is_alphanumeric() => Some(c),
            _ => None,
        })
        .collect()
}

/// The anchors of a markdown file's headings; a repeated heading gets `-1`, `-2`, ... as
/// on GitHub. Headings are read from the raw lines (code spans count as their text).
fn anchors(text: &str) -> Vec<String> {
    let mut seen: HashMap<String, usize> = HashMap::new();
    let mut out = Vec::new();
    for line in outside_fences(text) {
        let hashes = line.chars().take_while(|&c| c == '#').count();
        if !(1..=6).contains(&hashes) || !line[hashes..].starts_with(' ') {
            continue;
        }
        let title = line[hashes..].trim().trim_end_matches('#').trim();
        let base = slug(title);
        let n = seen.entry(base.clone()).or_insert(0);
        out.push(if *n == 0 {
            base.clone()
        } else {
            format!("{base}-{n}")
        });
        *n += 1;
    }
    out
}

/// The targets of the markdown links `[text](target)` and images `![alt](target)` of a
/// text, in order (a title after the target, `(path "title")`, is dropped).
fn link_targets(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for line in prose_lines(text) {
        let mut rest = line.as_str();
        while let Some(close) = rest.find("](") {
            let after = &rest[close + 2..];
            let Some(end) = after.find(')') else { break };
            let target = after[..end].split_whitespace().next().unwrap_or("");
            // a link needs its opening bracket before the `](`
            if rest[..close].contains('[') {
                out.push(target.to_string());
            }
            rest = &after[end + 1..];
        }
    }
    out
}

/// What is wrong with the links of `file` (a markdown file inside `root`), one message
/// per broken link or anchor.
fn check_file(root: &Path, file: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    let name = file
        .strip_prefix(root)
        .unwrap_or(file)
        .display()
        .to_string();
    let dir = file.parent().unwrap();
    let mut errors = Vec::new();
    for target in link_targets(&text) {
        let lower = target.to_lowercase();
        if lower.starts_with("http://")
            || lower.starts_with("https://")
            || lower.starts_with("mailto:")
        {
            continue;
        }
        if target.is_empty() {
            errors.push(format!("{name}: empty link target"));
            continue;
        }
        let (path, anchor) = match target.split_once('#') {
            Some((p, a)) => (p, Some(a)),
            None => (target.as_str(), None),
        };
        let resolved = if path.is_empty() {
            file.to_path_buf()
        } else {
            dir.join(path)
        };
        if !resolved.exists() {
            errors.push(format!(
                "{name}: link to `{target}`: {} does not exist",
                resolved.display()
            ));
            continue;
        }
        if let Some(anchor) = anchor
            && resolved.extension().is_some_and(|e| e == "md")
        {
            let linked = std::fs::read_to_string(&resolved).unwrap();
            if !anchors(&linked).iter().any(|a| a == anchor) {
                errors.push(format!(
                    "{name}: link to `{target}`: no heading with anchor #{anchor} in {}",
                    resolved.display()
                ));
            }
        }
    }
    errors
}

/// README.md and every docs/*.md.
fn doc_files(root: &Path) -> Vec<PathBuf> {
    let mut files = vec![root.join("README.md")];
    let mut pages: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .expect("a docs/ folder")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    pages.sort();
    files.extend(pages);
    files
}

#[test]
fn every_relative_link_and_anchor_resolves() {
    let root = root();
    let errors: Vec<String> = doc_files(&root)
        .iter()
        .flat_map(|f| check_file(&root, f))
        .collect();
    assert!(errors.is_empty(), "broken links:\n{}", errors.join("\n"));
}

#[test]
fn readme_is_a_short_front_door() {
    let text = std::fs::read_to_string(root().join("README.md")).unwrap();
    let lines = text.lines().count();
    assert!(
        lines <= README_MAX_LINES,
        "README.md has {lines} lines, at most {README_MAX_LINES}: move the detail into docs/"
    );
    // its first lines are the two commands a new user needs
    let head: Vec<&str> = text.lines().take(6).collect();
    let head = head.join("\n");
    assert!(
        head.contains("cargo run --release -- run scenarios/"),
        "{head}"
    );
    assert!(head.contains("cargo test --release"), "{head}");
}

#[test]
fn docs_has_the_pages_the_readme_links_and_every_page_is_linked() {
    let root = root();
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let linked: Vec<String> = link_targets(&readme)
        .into_iter()
        .filter_map(|t| {
            let path = t.split('#').next().unwrap().to_string();
            path.starts_with("docs/").then_some(path)
        })
        .collect();
    assert!(!linked.is_empty(), "README.md links no page of docs/");
    for page in &linked {
        assert!(
            root.join(page).is_file(),
            "README.md links {page}, which docs/ lacks"
        );
    }
    for page in doc_files(&root).iter().skip(1) {
        let rel = format!("docs/{}", page.file_name().unwrap().to_string_lossy());
        assert!(linked.contains(&rel), "{rel} is not linked from README.md");
    }
}

/// The checker itself: a broken link, a missing file of an image and a missing anchor are
/// reported, while good links, web links, code and fenced blocks are not.
#[test]
fn the_checker_reports_broken_links_and_anchors() {
    let dir = std::env::temp_dir().join(format!("mixdem-docs-links-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("docs")).unwrap();
    std::fs::write(dir.join("docs/pic.png"), b"").unwrap();
    std::fs::write(
        dir.join("docs/page.md"),
        "# Page\n\n## Exit codes\n\n## `mixdem run`: options\n\n## Exit codes\n",
    )
    .unwrap();
    let good = "# Top\n\n[a](docs/page.md) [b](docs/page.md#exit-codes) [c](docs/page.md#exit-codes-1)\n\
                [d](docs/page.md#mixdem-run-options) ![p](docs/pic.png) [self](#top)\n\
                [w](https://example.com/x) [m](mailto:a@b.c) `[code](nowhere.md)`\n\
                ```\n[fenced](nowhere.md)\n```\n";
    std::fs::write(dir.join("README.md"), good).unwrap();
    let errors = check_file(&dir, &dir.join("README.md"));
    assert!(errors.is_empty(), "{errors:?}");

    let bad = "# Top\n\n[gone](docs/missing.md) ![img](docs/missing.png)\n\
               [anchor](docs/page.md#no-such-heading) [here](#nowhere)\n";
    std::fs::write(dir.join("README.md"), bad).unwrap();
    let errors = check_file(&dir, &dir.join("README.md"));
    assert_eq!(errors.len(), 4, "{errors:?}");
    assert!(errors[0].contains("docs/missing.md"), "{errors:?}");
    assert!(errors[1].contains("docs/missing.png"), "{errors:?}");
    assert!(errors[2].contains("#no-such-heading"), "{errors:?}");
    assert!(errors[3].contains("#nowhere"), "{errors:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn slugs_follow_github() {
    assert_eq!(
        slug("Run status (`run.json` `status`)"),
        "run-status-runjson-status"
    );
    assert_eq!(slug("Fuzzing: no-panic runs"), "fuzzing-no-panic-runs");
    assert_eq!(
        slug("The validation suite (`mixdem validate`)"),
        "the-validation-suite-mixdem-validate"
    );
    assert_eq!(slug("snake_case and CAPS"), "snake_case-and-caps");
}
