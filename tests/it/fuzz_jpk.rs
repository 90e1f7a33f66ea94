//! Fuzzing the JPK reader (proptest): real archives of the corpus (`tests/fuzz/corpus/`: a
//! format-0.12 single curve with 16-bit data, `spot3.jpk-force`, and a 4-curve QI map with
//! shared-data indirection, `qi4.jpk-qi-data`, both from the afmformats sdist, MIT) mutated
//! inside the container: a `.properties` entry edited with JPK's own tokens (escapes, `.*`
//! pointers, NaN, huge counts, encoder and slot names), a `.dat` cut, grown or flipped, an
//! entry deleted or moved, the archive's raw bytes flipped or cut, entries stored or
//! deflated. Whatever the bytes, opening the file, each curve's metadata and each curve give a
//! value that passes the reader's checks or an error that names the file; nothing panics.
//! Hostile size declarations (a zip bomb, a central directory that lies) are refused before
//! any large allocation.

use std::io::{Read, Write};
use std::path::Path;

use adhfit::io::{CurveFile, ReadOptions};
use proptest::prelude::*;

const CORPUS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fuzz/corpus");
const SEEDS: [&str; 2] = ["spot3.jpk-force", "qi4.jpk-qi-data"];

/// Tokens of JPK headers that make the reader work hard.
const TOKENS: [&str; 24] = [
    "=",
    "\\",
    "\\u00",
    "\\u00G5",
    "\\u00B5",
    "NaN",
    "1e400",
    "-1",
    "0",
    "1.0E12",
    "\n",
    "\r\n",
    "#",
    ".*",
    "lcd-info.*=1",
    "signedlong",
    "unsignedshort",
    "float-data",
    "volts",
    "base-calibration-slot=force",
    "extend",
    "pause",
    "retract",
    "constant-force-pause",
];

/// The entries of archive `bytes`, in order.
fn entries(bytes: &[u8]) -> Vec<(String, Vec<u8>)> {
    let mut z = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    (0..z.len())
        .map(|i| {
            let mut f = z.by_index(i).unwrap();
            let mut b = Vec::new();
            f.read_to_end(&mut b).unwrap();
            (f.name().to_string(), b)
        })
        .collect()
}

/// An archive of `entries` (the first of equal names), deflated or stored.
fn archive(entries: &[(String, Vec<u8>)], deflate: bool) -> Vec<u8> {
    let mut w = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let method = match deflate {
        true => zip::CompressionMethod::Deflated,
        false => zip::CompressionMethod::Stored,
    };
    let opts = zip::write::SimpleFileOptions::default().compression_method(method);
    let mut seen = std::collections::HashSet::new();
    for (name, data) in entries {
        // A moved entry may land on an existing name: the writer takes the first.
        if !seen.insert(name.as_str()) {
            continue;
        }
        if name.ends_with('/') {
            w.add_directory(name.as_str(), opts).unwrap();
        } else {
            w.start_file(name.as_str(), opts).unwrap();
            w.write_all(data).unwrap();
        }
    }
    w.finish().unwrap().into_inner()
}

/// One change of an archive.
#[derive(Clone, Debug)]
enum Change {
    /// Replace the text at an offset of a `.properties` entry by a token.
    Token(usize, usize, usize),
    /// Delete bytes of an entry.
    Cut(usize, usize, usize),
    /// Append bytes to an entry.
    Grow(usize, Vec<u8>),
    /// Set a byte of an entry.
    Flip(usize, usize, u8),
    /// Remove an entry.
    Remove(usize),
    /// Move an entry to another segment or curve folder.
    Move(usize, u8),
}

fn change() -> impl Strategy<Value = Change> {
    prop_oneof![
        4 => (any::<usize>(), any::<usize>(), 0..TOKENS.len())
            .prop_map(|(e, i, t)| Change::Token(e, i, t)),
        1 => (any::<usize>(), any::<usize>(), 1usize..64).prop_map(|(e, i, n)| Change::Cut(e, i, n)),
        1 => (any::<usize>(), prop::collection::vec(any::<u8>(), 1..16))
            .prop_map(|(e, v)| Change::Grow(e, v)),
        1 => (any::<usize>(), any::<usize>(), any::<u8>()).prop_map(|(e, i, b)| Change::Flip(e, i, b)),
        1 => any::<usize>().prop_map(Change::Remove),
        1 => (any::<usize>(), 0u8..4).prop_map(|(e, d)| Change::Move(e, d)),
    ]
}

fn mutate(mut es: Vec<(String, Vec<u8>)>, changes: &[Change]) -> Vec<(String, Vec<u8>)> {
    let props: Vec<usize> = (0..es.len())
        .filter(|&i| es[i].0.ends_with(".properties"))
        .collect();
    for c in changes {
        if es.is_empty() {
            break;
        }
        let n = es.len();
        match c {
            Change::Token(e, i, t) => {
                let Some(&k) = props.get(e % props.len().max(1)).filter(|&&k| k < n) else {
                    continue;
                };
                let b = &mut es[k].1;
                let at = i % (b.len() + 1);
                let end = b[at..]
                    .iter()
                    .position(|c| b"=\n".contains(c))
                    .map_or(b.len(), |p| at + p);
                b.splice(at..end, TOKENS[*t].bytes());
            }
            Change::Cut(e, i, k) => {
                let b = &mut es[e % n].1;
                let at = i % (b.len() + 1);
                let end = (at + k).min(b.len());
                b.drain(at..end);
            }
            Change::Grow(e, v) => es[e % n].1.extend(v),
            Change::Flip(e, i, x) => {
                let b = &mut es[e % n].1;
                if !b.is_empty() {
                    let at = i % b.len();
                    b[at] = *x;
                }
            }
            Change::Remove(e) => {
                es.remove(e % n);
            }
            Change::Move(e, d) => {
                let name = &mut es[e % n].0;
                *name = name
                    .replacen("segments/0/", &format!("segments/{d}/"), 1)
                    .replacen("index/1/", &format!("index/{}/", 7 + d), 1);
            }
        }
    }
    es
}

/// Opens `bytes` as file `name` and reads everything in it: the file, each curve's metadata and
/// each curve; every value must pass its checks, every error name the file.
fn read_all(dir: &Path, name: &str, bytes: &[u8], deep: bool) {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    let named = |e: adhfit::Error| {
        let m = e.to_string();
        assert!(m.contains(name), "error does not name the file: {m}");
    };
    let opts = ReadOptions {
        spring_constant: Some(0.05),
        ..ReadOptions::default()
    };
    let f = match CurveFile::open(&p, &opts) {
        Ok(f) => f,
        Err(e) => return named(e),
    };
    for i in 0..f.len().min(8) {
        match f.meta(i) {
            Ok(m) => assert!(m.segments.iter().all(|s| s.duration_s.is_some())),
            Err(e) => named(e),
        }
        match f.curve(i) {
            Ok(c) => {
                assert!(c.h.len() == c.force.len() && c.retract_start < c.h.len());
                assert!(c.h.iter().chain(&c.force).all(|v| v.is_finite()));
                if deep {
                    crate::fuzz::through_the_fit(c);
                }
            }
            Err(e) => named(e),
        }
    }
    assert!(f.meta(f.len()).is_err() && f.curve(f.len()).is_err());
}

fn seed(name: &str) -> Vec<u8> {
    std::fs::read(Path::new(CORPUS).join(name)).unwrap()
}

#[test]
fn the_jpk_corpus_reads() {
    for name in SEEDS {
        let f = CurveFile::open(&Path::new(CORPUS).join(name), &ReadOptions::default()).unwrap();
        for i in 0..f.len() {
            f.curve(i).unwrap();
        }
    }
}

/// A zip bomb (a 64 MiB header entry deflated to 64 kB) and a central directory that declares
/// 4 GiB for a `.dat`: refused naming the entry, before any large allocation, quickly.
#[test]
fn hostile_sizes_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let mut es = entries(&seed("spot3.jpk-force"));
    let header = "segments/0/segment-header.properties";
    let k = es.iter().position(|(n, _)| n == header).unwrap();
    es[k].1.extend(std::iter::repeat_n(b'#', 64 << 20));
    let bomb = archive(&es, true);
    assert!(bomb.len() < 1 << 20, "{} bytes", bomb.len());
    let p = dir.path().join("bomb.jpk-force");
    std::fs::write(&p, &bomb).unwrap();
    let e = CurveFile::open(&p, &ReadOptions::default())
        .and_then(|f| f.curve(0))
        .unwrap_err()
        .to_string();
    assert!(e.contains(header) && e.contains("bytes"), "{e}");
    // The central directory's uncompressed size of a channel set to 0xFFFFFFF0.
    let es = entries(&seed("spot3.jpk-force"));
    let mut bytes = archive(&es, false);
    let dat = b"segments/0/channels/vDeflection.dat";
    let cd = (0..bytes.len() - 4)
        .filter(|&i| bytes[i..i + 4] == [0x50, 0x4b, 0x01, 0x02])
        .find(|&i| bytes[i + 46..].starts_with(dat))
        .unwrap();
    bytes[cd + 24..cd + 28].copy_from_slice(&0xFFFF_FFF0u32.to_le_bytes());
    let p = dir.path().join("liar.jpk-force");
    std::fs::write(&p, &bytes).unwrap();
    let e = CurveFile::open(&p, &ReadOptions::default())
        .and_then(|f| f.curve(0))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("liar.jpk-force") && e.contains("vDeflection.dat"),
        "{e}"
    );
}

proptest! {
    #![proptest_config(crate::common::proptest_config(crate::fuzz::fuzz_cases() / 3))]

    #[test]
    fn jpk_reader_survives_mutated_archives(
        which in 0..SEEDS.len(),
        changes in prop::collection::vec(change(), 1..5),
        deflate in any::<bool>(),
        deep in prop::bool::weighted(0.05),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let es = mutate(entries(&seed(SEEDS[which])), &changes);
        read_all(dir.path(), SEEDS[which], &archive(&es, deflate), deep);
    }

    #[test]
    fn jpk_reader_survives_damaged_bytes(
        which in 0..SEEDS.len(),
        flips in prop::collection::vec((any::<usize>(), any::<u8>()), 1..4),
        cut in prop::option::weighted(0.3, any::<usize>()),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let mut b = seed(SEEDS[which]);
        for (i, x) in flips {
            let n = b.len();
            b[i % n] = x;
        }
        if let Some(c) = cut {
            let n = b.len();
            b.truncate(c % n);
        }
        read_all(dir.path(), SEEDS[which], &b, false);
    }
}
