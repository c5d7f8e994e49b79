//! The generator without the binary: determinism, coverage of every command, option
//! and model kind, and the mutations' effect on the text.

use std::collections::BTreeSet;
use std::path::Path;

use ambkit_fuzz::case::generate;
use ambkit_fuzz::examples::Examples;
use ambkit_fuzz::mutate::{self, Corruption, MatrixFormat, Mutation, NewValue, Seg, TextOp};
use ambkit_fuzz::spec::{COMMANDS, ModelKind};
use ambkit_fuzz::values::Profile;

#[allow(clippy::unwrap_used, reason = "test helper")]
fn examples() -> Examples {
    Examples::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")).unwrap()
}

#[test]
fn every_model_kind_has_examples() {
    let ex = examples();
    for k in ModelKind::ALL {
        assert!(!ex.of_kind(k).is_empty(), "no {} example", k.name());
    }
    let lti = ex.get("lti/state_space.toml").unwrap();
    assert!(lti.side_files.iter().any(|(n, _)| n == "A.npy"));
}

#[test]
fn cases_are_deterministic() {
    let ex = examples();
    for i in 0..200 {
        let a = generate(&ex, 7, i, Profile::Full).materialize(&ex);
        let b = generate(&ex, 7, i, Profile::Full).materialize(&ex);
        assert_eq!(a.argv, b.argv);
        assert_eq!(a.files, b.files);
    }
}

#[test]
fn a_sample_reaches_every_command_option_and_kind() {
    let ex = examples();
    let mut commands = BTreeSet::new();
    let mut options = BTreeSet::new();
    let mut kinds = BTreeSet::new();
    let mut modes = BTreeSet::new();
    for profile in [Profile::Full, Profile::Quick] {
        for i in 0..3000 {
            let c = generate(&ex, 3, i, profile);
            if let Some(e) = c.example.as_deref().and_then(|r| ex.get(r)) {
                kinds.insert(e.kind);
            }
            for a in &c.args {
                options.insert(format!("{} {}", c.command, a.name));
            }
            modes.insert(format!("{:?}", c.mode));
            commands.insert(c.command);
        }
    }
    for spec in COMMANDS {
        assert!(
            commands.contains(&spec.name()),
            "{} never drawn",
            spec.name()
        );
        for o in spec.options {
            let key = format!("{} {}", spec.name(), o.name);
            assert!(options.contains(&key), "{key} never drawn");
        }
    }
    assert_eq!(kinds.len(), ModelKind::ALL.len());
    assert_eq!(modes.len(), 4);
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn structural_mutations_reach_the_text() {
    let src = b"[a]\nx = 1.5\nn = 3\nm = [[1.0, 2.0], [3.0, 4.0]]\n";
    let key = |k: &str| vec![Seg::Key("a".into()), Seg::Key(k.into())];
    let (b, _) = mutate::apply(
        src,
        &[],
        &[Mutation::Set(
            key("x"),
            NewValue::Toml(toml::Value::Float(f64::NAN)),
        )],
    );
    assert!(text(&b).contains("x = nan"), "{}", text(&b));
    let (b, _) = mutate::apply(
        src,
        &[],
        &[Mutation::Set(
            key("n"),
            NewValue::HugeInt("99999999999999999999".into()),
        )],
    );
    assert!(
        text(&b).contains("n = 99999999999999999999\n"),
        "{}",
        text(&b)
    );
    let (b, sides) = mutate::apply(
        src,
        &[],
        &[Mutation::Externalize {
            path: key("m"),
            file: "m0.csv".into(),
            format: MatrixFormat::Csv,
            corrupt: None,
        }],
    );
    assert!(text(&b).contains("m = \"m0.csv\""));
    assert_eq!(
        sides,
        vec![("m0.csv".to_string(), b"1.0,2.0\n3.0,4.0\n".to_vec())]
    );
    let (b, _) = mutate::apply(src, &[], &[Mutation::Delete(key("x"))]);
    assert!(!text(&b).contains("x ="));
    let (b, _) = mutate::apply(src, &[], &[Mutation::Text(TextOp::DuplicateKey(0.0))]);
    assert_eq!(text(&b).matches("x = 1.5").count(), 2);
    let (_, sides) = mutate::apply(
        src,
        &[("A.npy".into(), b"abcdef".to_vec())],
        &[Mutation::CorruptSide(
            "A.npy".into(),
            Corruption::Truncate(0.5),
        )],
    );
    assert_eq!(sides[0].1, b"abc");
    // Unmutated: the bundled bytes as they are (comments kept).
    let (b, _) = mutate::apply(b"# c\n[a]\nx = 1\n", &[], &[]);
    assert_eq!(b, b"# c\n[a]\nx = 1\n");
}
