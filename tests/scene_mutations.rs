//! Scene files that are wrong in every way we could think of (issue 17): the shipped scenes with a line
//! deleted, a key renamed, a value of the wrong type or a NaN/inf/negative/huge number, the text cut
//! anywhere, bytes flipped, and random TOML. The parser and validator never panic, and every refusal
//! names the key or the line.

use plunge::Scene;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// SplitMix64.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

const BAD_VALUES: [&str; 16] = [
    "nan",
    "inf",
    "-inf",
    "-1.0",
    "0",
    "0.0",
    "1e300",
    "-1e300",
    "1e-300",
    "99999999999999999999",
    "\"text\"",
    "true",
    "[1, 2, 3]",
    "{ a = 1 }",
    "[]",
    "1979-05-27T07:32:00Z",
];

fn shipped_scenes() -> Vec<(String, String)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut scenes: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    scenes.sort();
    scenes
}

/// Tallies of the outcomes, and the refusals that name neither a key nor a line.
#[derive(Default)]
struct Tally {
    texts: usize,
    accepted: usize,
    refused: usize,
    unnamed: Vec<String>,
}

impl Tally {
    fn check(&mut self, what: &str, text: &str) {
        self.texts += 1;
        let outcome = catch_unwind(AssertUnwindSafe(|| Scene::from_toml(text)));
        match outcome {
            Err(_) => panic!("the scene parser panicked on {what}:\n{text}"),
            Ok(Ok(_)) => self.accepted += 1,
            Ok(Err(e)) => {
                self.refused += 1;
                let names_line = e.message.contains("line ");
                if e.key.is_empty() && !names_line {
                    self.unnamed.push(format!("{what}: {e}"));
                }
            }
        }
    }
}

/// The `key = value` lines of a scene: (line index, key, value).
fn assignments(text: &str) -> Vec<(usize, String, String)> {
    text.lines()
        .enumerate()
        .filter_map(|(k, line)| {
            let line = line.trim();
            if line.starts_with('#') || line.starts_with('[') {
                return None;
            }
            let (key, value) = line.split_once('=')?;
            Some((k, key.trim().to_string(), value.trim().to_string()))
        })
        .collect()
}

fn replace_line(text: &str, k: usize, new: Option<&str>) -> String {
    let mut lines: Vec<&str> = text.lines().collect();
    match new {
        Some(n) => lines[k] = n,
        None => {
            lines.remove(k);
        }
    }
    lines.join("\n")
}

#[test]
fn mutated_shipped_scenes_never_panic_and_every_refusal_names_the_key_or_the_line() {
    let mut tally = Tally::default();
    let mut rng = Rng(17);
    for (name, text) in shipped_scenes() {
        tally.check(&name, &text);
        // Every line deleted, every key renamed, every value replaced by every bad value.
        for k in 0..text.lines().count() {
            tally.check(
                &format!("{name} without line {}", k + 1),
                &replace_line(&text, k, None),
            );
        }
        for (k, key, value) in assignments(&text) {
            let renamed = format!("{key}x = {value}");
            tally.check(
                &format!("{name}: {key} renamed"),
                &replace_line(&text, k, Some(&renamed)),
            );
            for bad in BAD_VALUES {
                let line = format!("{key} = {bad}");
                tally.check(
                    &format!("{name}: {key} = {bad}"),
                    &replace_line(&text, k, Some(&line)),
                );
            }
        }
        // Cut after every byte (at character boundaries).
        for cut in (0..text.len()).filter(|c| text.is_char_boundary(*c)) {
            tally.check(&format!("{name} cut at byte {cut}"), &text[..cut]);
        }
        // Random bytes: 300 single-byte changes and 100 insertions of random runs, as lossy UTF-8.
        for _ in 0..300 {
            let mut bytes = text.clone().into_bytes();
            let at = rng.below(bytes.len());
            bytes[at] = rng.next() as u8;
            let t = String::from_utf8_lossy(&bytes).into_owned();
            tally.check(&format!("{name} with byte {at} changed"), &t);
        }
        for _ in 0..100 {
            let mut bytes = text.clone().into_bytes();
            let at = rng.below(bytes.len());
            let run: Vec<u8> = (0..1 + rng.below(16)).map(|_| rng.next() as u8).collect();
            bytes.splice(at..at, run);
            let t = String::from_utf8_lossy(&bytes).into_owned();
            tally.check(&format!("{name} with random bytes at {at}"), &t);
        }
    }
    println!(
        "scene mutations: {} texts, {} accepted, {} refused, {} refusals naming neither key nor line",
        tally.texts,
        tally.accepted,
        tally.refused,
        tally.unnamed.len()
    );
    assert!(
        tally.unnamed.is_empty(),
        "{:#?}",
        &tally.unnamed[..tally.unnamed.len().min(20)]
    );
}

#[test]
fn random_toml_scenes_never_panic_and_every_refusal_names_the_key_or_the_line() {
    let keys: Vec<&str> = plunge::scene::SCENE_KEYS.iter().map(|k| k.key).collect();
    let mut rng = Rng(4711);
    let mut tally = Tally::default();
    for _ in 0..3000 {
        let mut text = String::new();
        for _ in 0..rng.below(8) {
            let key = if rng.below(10) == 0 {
                "numerics.no_such_key"
            } else {
                keys[rng.below(keys.len())]
            };
            let (section, field) = key.split_once('.').unwrap();
            let value = if rng.below(2) == 0 {
                BAD_VALUES[rng.below(BAD_VALUES.len())].to_string()
            } else {
                format!("{}", (rng.next() % 2000) as f64 / 1000.0)
            };
            text.push_str(&format!("[{section}]\n{field} = {value}\n"));
        }
        tally.check("random scene", &text);
    }
    println!(
        "random scenes: {} texts, {} accepted, {} refused, {} refusals naming neither key nor line",
        tally.texts,
        tally.accepted,
        tally.refused,
        tally.unnamed.len()
    );
    assert!(
        tally.unnamed.is_empty(),
        "{:#?}",
        &tally.unnamed[..tally.unnamed.len().min(20)]
    );
}
