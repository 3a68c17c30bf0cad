//! `lightrig_rig::edit`: edits go to the file the value comes from, keep
//! every other byte, are validated by the reader with the file's own
//! messages, and are saved atomically; undo, redo and reload.

use lightrig_rig::edit::{Edit, EditSession};
use lightrig_rig::ErrorKind;
use std::path::{Path, PathBuf};

/// A folder of `.rig` files.
struct Files {
    dir: tempfile::TempDir,
}

impl Files {
    fn new(files: &[(&str, &str)]) -> Self {
        let dir = tempfile::tempdir().unwrap();
        for (name, text) in files {
            std::fs::write(dir.path().join(name), text).unwrap();
        }
        Self { dir }
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    fn canonical(&self, name: &str) -> PathBuf {
        self.path(name).canonicalize().unwrap()
    }

    fn read(&self, name: &str) -> String {
        std::fs::read_to_string(self.path(name)).unwrap()
    }

    fn write(&self, name: &str, text: &str) {
        std::fs::write(self.path(name), text).unwrap();
    }

    fn open(&self, name: &str) -> EditSession {
        EditSession::open(&self.path(name)).unwrap_or_else(|e| panic!("{e}"))
    }

    /// The names in the folder, sorted.
    fn listing(&self) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(self.dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }
}

fn set(table: &str, name: Option<&str>, key: &str, value: &str) -> Edit {
    Edit {
        table: table.into(),
        name: name.map(Into::into),
        key: key.into(),
        value: Some(value.into()),
    }
}

fn light(name: &str, key: &str, value: &str) -> Edit {
    set("light", Some(name), key, value)
}

fn remove(name: &str, key: &str) -> Edit {
    Edit {
        value: None,
        ..light(name, key, "")
    }
}

/// `text` with its one occurrence of `from` replaced by `to`.
fn replace_once(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "{from:?} in {text:?}");
    text.replacen(from, to, 1)
}

const BASE: &str = "\
# Shared lights of the sequence.
[[light]]
name = \"key\"
from = [2, 4, 2]     # high, camera left
to = [0, 0, 0]
intensity = 2        # stops: see the notes
color = [1, 0.8, 0.6]

[[light]]
name = \"rim\"
intensity = 1
";

const SHOT: &str = "\
include = \"base.rig\"

# This shot: the key is softer.
[[light]]
name = \"key\"
width_edge = 0.3   # soft

[render]
spp = 4
";

fn shot() -> Files {
    Files::new(&[("base.rig", BASE), ("shot.rig", SHOT)])
}

#[test]
fn an_edit_of_a_root_value_changes_only_that_value() {
    let f = shot();
    let mut s = f.open("shot.rig");
    let doc = s.apply(&[light("key", "width_edge", "0.45")]).unwrap();
    let shape = doc.lights[0].params.shape.unwrap();
    assert_eq!(shape.edges.left, 0.45);
    assert!(s.is_dirty());
    // Nothing is written before save.
    assert_eq!(f.read("shot.rig"), SHOT);
    let written = s.save().unwrap();
    assert_eq!(written, vec![f.canonical("shot.rig")]);
    assert_eq!(
        f.read("shot.rig"),
        replace_once(SHOT, "width_edge = 0.3   #", "width_edge = 0.45   #")
    );
    assert_eq!(f.read("base.rig"), BASE);
    assert!(!s.is_dirty());
    // The saved file reads as the session's document.
    let loaded = lightrig_rig::load(&f.path("shot.rig")).unwrap();
    assert_eq!(&loaded, s.document());
}

#[test]
fn an_edit_of_an_included_value_changes_the_included_file() {
    let f = shot();
    let mut s = f.open("shot.rig");
    assert_eq!(
        s.value_of("light", Some("key"), "intensity"),
        Some((f.canonical("base.rig"), "2".to_owned()))
    );
    assert_eq!(
        s.value_of("light", Some("key"), "width_edge"),
        Some((f.canonical("shot.rig"), "0.3".to_owned()))
    );
    assert_eq!(s.value_of("light", Some("key"), "falloff"), None);
    assert_eq!(s.value_of("render", None, "spp").unwrap().1, "4");
    let doc = s
        .apply(&[
            light("key", "intensity", "0.75"),
            light("key", "color", "[0.5, 0.5, 1]"),
        ])
        .unwrap();
    assert_eq!(doc.lights[0].params.intensity, 0.75);
    assert_eq!(doc.lights[0].params.color, glam::Vec3::new(0.5, 0.5, 1.0));
    assert_eq!(s.save().unwrap(), vec![f.canonical("base.rig")]);
    assert_eq!(f.read("shot.rig"), SHOT);
    let expected = replace_once(BASE, "intensity = 2        #", "intensity = 0.75        #");
    let expected = replace_once(&expected, "[1, 0.8, 0.6]", "[0.5, 0.5, 1]");
    assert_eq!(f.read("base.rig"), expected);
}

#[test]
fn a_key_no_file_sets_goes_to_the_root_table_else_to_the_include() {
    let f = shot();
    let mut s = f.open("shot.rig");
    // The root has the key light: the new key goes at the end of its table.
    s.apply(&[light("key", "falloff", "2")]).unwrap();
    // The rim light is only in base.rig.
    s.apply(&[light("rim", "falloff", "1")]).unwrap();
    // No file has [camera]: it is added to the root.
    let doc = s.apply(&[set("camera", None, "fov", "30")]).unwrap();
    assert_eq!(doc.lights[0].params.falloff, 2.0);
    assert_eq!(doc.lights[1].params.falloff, 1.0);
    let mut written = s.save().unwrap();
    written.sort();
    let mut expected = vec![f.canonical("base.rig"), f.canonical("shot.rig")];
    expected.sort();
    assert_eq!(written, expected);
    assert_eq!(
        f.read("shot.rig"),
        replace_once(SHOT, "# soft\n", "# soft\nfalloff = 2\n") + "\n[camera]\nfov = 30\n"
    );
    assert_eq!(
        f.read("base.rig"),
        replace_once(BASE, "intensity = 1\n", "intensity = 1\nfalloff = 1\n")
    );
    assert_eq!(
        lightrig_rig::load(&f.path("shot.rig")).unwrap(),
        *s.document()
    );
}

#[test]
fn comments_layout_and_line_endings_are_kept_byte_for_byte() {
    let text = "\
# A file with everything a person writes.\r
\r
[render]   # header comment\r
  width  =   320 # px\r
  spp=2\r
\r
[[light]]\r
    name = 'key'      # literal string\r
    color = [ 1.0 , 0.5,\r
              0.25 ]  # on two lines\r
    intensity = 1_000.0e-3   # underscores\r
    # a comment between keys\r
    roundness = 0.50\r
\r
# trailing comment, no newline at the end";
    let f = Files::new(&[("a.rig", text)]);
    let mut s = f.open("a.rig");
    let doc = s.apply(&[light("key", "roundness", "0.25")]).unwrap();
    assert_eq!(doc.lights[0].params.shape.unwrap().roundness, 0.25);
    s.apply(&[set("render", None, "spp", "8")]).unwrap();
    s.apply(&[light("key", "falloff", "2")]).unwrap();
    s.save().unwrap();
    let expected = replace_once(text, "roundness = 0.50", "roundness = 0.25");
    let expected = replace_once(&expected, "spp=2", "spp=8");
    let expected = replace_once(
        &expected,
        "roundness = 0.25\r\n",
        "roundness = 0.25\r\n    falloff = 2\r\n",
    );
    assert_eq!(f.read("a.rig"), expected);
}

/// The message, line, column, key, kind and help an invalid edit gives are
/// those of the same value written in the file; the disk is untouched.
#[test]
fn an_invalid_value_is_the_files_own_error_and_changes_nothing() {
    for (edit, from, to) in [
        (
            light("key", "width_edge", "-0.5"),
            "width_edge = 0.3",
            "width_edge = -0.5",
        ),
        (
            light("key", "width_edge", "\"wide\""),
            "width_edge = 0.3",
            "width_edge = \"wide\"",
        ),
        (
            light("key", "width_edge", "[1, 2]"),
            "width_edge = 0.3",
            "width_edge = [1, 2]",
        ),
        (
            light("key", "shape", "\"round\""),
            "# soft\n",
            "# soft\nshape = \"round\"\n",
        ),
        (
            light("key", "angle", "95"),
            "# soft\n",
            "# soft\nangle = 95\n",
        ),
        (set("render", None, "spp", "0"), "spp = 4", "spp = 0"),
    ] {
        let f = shot();
        let mut s = f.open("shot.rig");
        let before = s.document().clone();
        let err = s.apply(std::slice::from_ref(&edit)).unwrap_err();
        assert_eq!(s.document(), &before, "{edit:?}");
        assert!(!s.is_dirty());
        assert_eq!(f.read("shot.rig"), SHOT);
        // The same value written in the file.
        f.write("shot.rig", &replace_once(SHOT, from, to));
        let file_err = lightrig_rig::load(&f.path("shot.rig")).unwrap_err();
        assert_eq!(err.to_string(), file_err.to_string(), "{edit:?}");
        assert_eq!(err.kind(), file_err.kind());
        assert_eq!(err.span(), file_err.span());
        assert_eq!(err.file(), Some(f.path("shot.rig").as_path()));
        // A later valid edit still works from the unchanged state.
        f.write("shot.rig", SHOT);
        s.apply(&[light("key", "width_edge", "0.2")]).unwrap();
    }
}

#[test]
fn an_invalid_value_in_an_included_file_names_that_file_and_line() {
    let f = shot();
    let mut s = f.open("shot.rig");
    let err = s.apply(&[light("rim", "intensity", "-1")]).unwrap_err();
    assert_eq!(err.file(), Some(f.dir.path().join("base.rig").as_path()));
    assert_eq!(err.line(), Some(11));
    assert_eq!(err.key(), "[[light]] \"rim\" → intensity");
    assert_eq!(err.message(), "must be >= 0, got -1");
    assert_eq!(f.read("base.rig"), BASE);
}

#[test]
fn a_batch_is_all_or_nothing() {
    let f = shot();
    let mut s = f.open("shot.rig");
    let err = s
        .apply(&[
            light("key", "intensity", "3"),
            light("key", "roundness", "2"),
        ])
        .unwrap_err();
    assert_eq!(err.message(), "must be in [0, 1], got 2");
    assert_eq!(s.document().lights[0].params.intensity, 2.0);
    assert!(!s.is_dirty());
    assert!(s.undo().is_none());
    // A batch may go through a state the file would reject: `angle` and
    // `width` together are a conflict, one after the other is not.
    let f = Files::new(&[("a.rig", "[[light]]\nname = \"k\"\nangle = 30\n")]);
    let mut s = f.open("a.rig");
    let e = s.apply(&[light("k", "width", "0.2")]).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Conflict);
    let doc = s
        .apply(&[remove("k", "angle"), light("k", "width", "0.2")])
        .unwrap();
    assert_eq!(doc.lights[0].params.shape.unwrap().width, 0.2);
}

#[test]
fn a_value_that_is_not_toml_is_rejected_at_the_key() {
    let f = shot();
    let mut s = f.open("shot.rig");
    for bad in [
        "0.3 0.4",
        "[1, 2",
        "tru",
        "",
        "1\n[render]\nspp = 9",
        "1 # note",
    ] {
        let err = s.apply(&[light("key", "width_edge", bad)]).unwrap_err();
        assert_eq!(err.kind(), ErrorKind::Syntax, "{bad:?}: {err}");
        assert_eq!(err.line(), Some(6), "{bad:?}");
        assert_eq!(err.key(), "[[light]] \"key\" → width_edge");
        assert!(err.message().contains("is not a TOML value"), "{err}");
    }
    // A key the table lacks: at the table it would be added to (the rim
    // light is in base.rig, at line 9).
    let err = s.apply(&[light("rim", "falloff", "2 2")]).unwrap_err();
    assert_eq!(err.kind(), ErrorKind::Syntax);
    assert_eq!(err.file(), Some(f.dir.path().join("base.rig").as_path()));
    assert_eq!(err.line(), Some(9));
    assert!(!s.is_dirty());
}

#[test]
fn unknown_tables_names_and_keys_say_what_is_meant() {
    let f = shot();
    let mut s = f.open("shot.rig");
    let e = s.apply(&[light("key", "widht", "0.3")]).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::UnknownKey);
    assert_eq!(e.message(), "unknown key `widht` in [[light]]");
    assert_eq!(e.help(), Some("did you mean `width`?"));
    assert_eq!(e.key(), "[[light]] \"key\" → widht");
    // At the light's first definition.
    assert_eq!(e.file(), Some(f.dir.path().join("base.rig").as_path()));
    assert_eq!(e.line(), Some(2));
    // The reader's help for a key of another table.
    let e = s.apply(&[light("key", "center", "[0, 1, 0]")]).unwrap_err();
    assert_eq!(
        e.help(),
        Some("`center` is a key of [[blocker]], not of [[light]]")
    );
    let e = s.apply(&[light("rimm", "intensity", "1")]).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::UnknownReference);
    assert_eq!(e.message(), "no [[light]] named \"rimm\"");
    assert_eq!(e.help(), Some("did you mean \"rim\"?"));
    let e = s.apply(&[light("fill", "intensity", "1")]).unwrap_err();
    assert_eq!(e.help(), Some("the lights are \"key\", \"rim\""));
    let e = s
        .apply(&[set("lihgt", Some("key"), "intensity", "1")])
        .unwrap_err();
    assert_eq!(e.kind(), ErrorKind::UnknownKey);
    assert_eq!(e.help(), Some("did you mean `light`?"));
    let e = s
        .apply(&[set("light", None, "intensity", "1")])
        .unwrap_err();
    assert_eq!(e.kind(), ErrorKind::MissingKey);
    let e = s
        .apply(&[set("render", Some("x"), "spp", "1")])
        .unwrap_err();
    assert_eq!(e.kind(), ErrorKind::InvalidValue);
    let e = s.apply(&[light("key", "name", "\"fill\"")]).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::InvalidValue);
    assert_eq!(e.help(), Some("rename it in the file"));
    assert!(!s.is_dirty());
}

#[test]
fn an_animated_value_is_edited_in_the_file() {
    let text = "[[light]]\nname = \"key\"\nintensity = [[1, 0.0], [24, 1.5]]\n\
                from = { keys = [[1, [0, 5, 0]], [24, [1, 5, 0]]] }\nto = [0, 0, 0]\n";
    let f = Files::new(&[("a.rig", text)]);
    let mut s = f.open("a.rig");
    for (key, line) in [("intensity", 3), ("from", 4)] {
        let e = s.apply(&[light("key", key, "1")]).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::InvalidValue);
        assert_eq!(e.message(), format!("`{key}` is animated (keys per frame)"));
        assert_eq!(e.help(), Some("edit its keys in the file"));
        assert_eq!((e.line(), e.column()), (Some(line), Some(1)));
        let e = s.apply(&[remove("key", key)]).unwrap_err();
        assert!(e.message().contains("animated"), "{e}");
    }
    // A constant vector is not keys.
    s.apply(&[light("key", "to", "[0, 1, 0]")]).unwrap();
    assert_eq!(
        s.value_of("light", Some("key"), "intensity").unwrap().1,
        "[[1, 0.0], [24, 1.5]]"
    );
}

#[test]
fn removing_a_key_removes_its_line_and_shows_the_included_value() {
    let f = shot();
    let mut s = f.open("shot.rig");
    // The root overrides the rim's intensity; removing it shows base.rig's.
    s.apply(&[light("rim", "intensity", "3")]).unwrap();
    s.apply(&[set("light", Some("key"), "width_edge", "0.3")])
        .unwrap();
    let doc = s.apply(&[remove("key", "width_edge")]).unwrap();
    // The light's default edge again.
    assert_eq!(doc.lights[0].params.shape.unwrap().edges.left, 0.1);
    s.save().unwrap();
    assert_eq!(
        f.read("shot.rig"),
        replace_once(SHOT, "width_edge = 0.3   # soft\n", "")
    );
    // A key written in two layers: remove the root's, the include's shows.
    let f = Files::new(&[
        ("base.rig", "[[light]]\nname = \"k\"\nintensity = 2\n"),
        (
            "shot.rig",
            "include = \"base.rig\"\n[[light]]\nname = \"k\"\nintensity = 5\n",
        ),
    ]);
    let mut s = f.open("shot.rig");
    assert_eq!(s.document().lights[0].params.intensity, 5.0);
    let doc = s.apply(&[remove("k", "intensity")]).unwrap();
    assert_eq!(doc.lights[0].params.intensity, 2.0);
    assert_eq!(
        s.value_of("light", Some("k"), "intensity"),
        Some((f.canonical("base.rig"), "2".to_owned()))
    );
    // Removing a key no file sets changes nothing.
    s.apply(&[remove("k", "falloff")]).unwrap();
    s.save().unwrap();
    assert_eq!(
        f.read("shot.rig"),
        "include = \"base.rig\"\n[[light]]\nname = \"k\"\n"
    );
}

#[test]
fn undo_and_redo_step_through_applied_batches() {
    let f = shot();
    let mut s = f.open("shot.rig");
    let intensity = |s: &EditSession| s.document().lights[0].params.intensity;
    assert!(s.undo().is_none());
    s.apply(&[light("key", "intensity", "3")]).unwrap();
    s.apply(&[light("key", "intensity", "4"), light("key", "falloff", "1")])
        .unwrap();
    assert_eq!(intensity(&s), 4.0);
    assert_eq!(s.undo().unwrap().lights[0].params.intensity, 3.0);
    assert_eq!(s.document().lights[0].params.falloff, 0.0);
    assert_eq!(s.undo().unwrap().lights[0].params.intensity, 2.0);
    assert!(!s.is_dirty());
    assert!(s.undo().is_none());
    assert_eq!(s.redo().unwrap().lights[0].params.intensity, 3.0);
    assert!(s.is_dirty());
    // An apply after an undo drops what could be redone.
    s.apply(&[light("key", "intensity", "5")]).unwrap();
    assert!(s.redo().is_none());
    assert_eq!(intensity(&s), 5.0);
    // Setting the value it has is no step.
    s.apply(&[light("key", "intensity", "5")]).unwrap();
    assert_eq!(s.undo().unwrap().lights[0].params.intensity, 3.0);
    // Undo after save: the file is not touched, the session is dirty.
    s.save().unwrap();
    assert!(s.undo().is_some());
    assert!(s.is_dirty());
    assert!(f.read("base.rig").contains("intensity = 3 "));
}

#[test]
fn reload_takes_what_changed_on_the_disk_and_keeps_the_rest() {
    let f = shot();
    let mut s = f.open("shot.rig");
    // An unsaved edit to the root.
    s.apply(&[light("key", "width_edge", "0.4")]).unwrap();
    // Someone edits base.rig in an editor.
    f.write(
        "base.rig",
        &replace_once(BASE, "intensity = 2 ", "intensity = 7 "),
    );
    let doc = s.reload().unwrap();
    assert_eq!(doc.lights[0].params.intensity, 7.0);
    assert_eq!(doc.lights[0].params.shape.unwrap().edges.left, 0.4);
    assert!(s.is_dirty());
    // The unsaved edit is still saved to the root alone.
    assert_eq!(s.save().unwrap(), vec![f.canonical("shot.rig")]);
    // Reloading after one's own save changes nothing.
    let before = s.document().clone();
    s.reload().unwrap();
    assert_eq!(s.document(), &before);
    // The reload is a step: undo gives the texts before it.
    assert_eq!(s.undo().unwrap().lights[0].params.intensity, 2.0);
    assert_eq!(s.redo().unwrap().lights[0].params.intensity, 7.0);
    // A file the reader rejects: an error, and the last good state stays.
    f.write(
        "base.rig",
        &replace_once(BASE, "intensity = 2 ", "intensity = -2 "),
    );
    let e = s.reload().unwrap_err();
    assert_eq!(e.message(), "must be >= 0, got -2");
    assert_eq!(e.line(), Some(6));
    assert_eq!(s.document(), &before);
    // An include added in the editor is read, and is in `files`.
    f.write("extra.rig", "[[blocker]]\nname = \"card\"\ncenter = [0, 1, 0]\nnormal = [0, 0, 1]\nwidth = 1\nheight = 1\n");
    f.write("base.rig", BASE);
    f.write(
        "shot.rig",
        &replace_once(
            &f.read("shot.rig"),
            "include = \"base.rig\"",
            "include = [\"base.rig\", \"extra.rig\"]",
        ),
    );
    let doc = s.reload().unwrap();
    assert_eq!(doc.blockers.len(), 1);
    assert_eq!(
        s.files(),
        vec![
            f.canonical("shot.rig"),
            f.canonical("base.rig"),
            f.canonical("extra.rig")
        ]
    );
}

#[test]
fn save_is_atomic_and_refuses_to_overwrite_an_outside_change() {
    let f = shot();
    let mut s = f.open("shot.rig");
    assert_eq!(s.save().unwrap(), Vec::<PathBuf>::new());
    s.apply(&[light("key", "intensity", "3")]).unwrap();
    s.save().unwrap();
    // No temporary file is left beside the files.
    assert_eq!(f.listing(), vec!["base.rig", "shot.rig"]);
    // base.rig changes on the disk while the session has an unsaved edit
    // of it: save does not overwrite it.
    s.apply(&[light("key", "intensity", "4")]).unwrap();
    let outside = replace_once(BASE, "name = \"rim\"", "name = \"rim2\"");
    f.write("base.rig", &outside);
    let e = s.save().unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Io);
    assert_eq!(e.file(), Some(f.canonical("base.rig").as_path()));
    assert!(e.message().contains("changed on the disk"), "{e}");
    assert_eq!(f.read("base.rig"), outside);
    assert_eq!(f.listing(), vec!["base.rig", "shot.rig"]);
    assert!(s.is_dirty());
}

#[test]
fn files_are_the_root_and_its_includes() {
    let f = shot();
    let s = f.open("shot.rig");
    assert_eq!(
        s.files(),
        vec![f.canonical("shot.rig"), f.canonical("base.rig")]
    );
    assert_eq!(s.text(&f.canonical("base.rig")), Some(BASE));
    assert_eq!(
        s.document().path.as_deref(),
        Some(f.path("shot.rig").as_path())
    );
    let _: &Path = s.document().path.as_deref().unwrap();
}

#[test]
fn a_session_can_move_between_threads() {
    fn send<T: Send + Sync>() {}
    send::<EditSession>();
    send::<Edit>();
}

#[test]
fn edits_serialize_as_the_files_words() {
    let e = light("key", "width_edge", "0.3");
    let json = serde_json::to_value(&e).unwrap();
    assert_eq!(
        json,
        serde_json::json!({"table": "light", "name": "key", "key": "width_edge", "value": "0.3"})
    );
    let back: Edit = serde_json::from_value(json).unwrap();
    assert_eq!(back, e);
}

mod property {
    use super::*;
    use proptest::prelude::*;

    /// Number keys of the light with the range [0, 1] inside theirs.
    const KEYS: [&str; 8] = [
        "intensity",
        "roundness",
        "falloff",
        "width_edge",
        "beam_distribution",
        "ambient",
        "cuton_edge",
        "ultraviolet",
    ];

    /// The lines of `old` without any key of `keys` appear, in order, in
    /// `new`: the edit changed nothing else.
    fn keeps_other_lines(old: &str, new: &str, keys: &[&str]) -> bool {
        let mut new_lines = new.lines();
        old.lines()
            .filter(|l| {
                !keys
                    .iter()
                    .any(|k| l.trim_start().starts_with(&format!("{k} =")))
            })
            .all(|l| new_lines.any(|n| n == l))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        /// Any batch of valid edits to either light saves to files that read
        /// as the session's document, with every other line kept.
        #[test]
        fn saved_edits_read_back_as_the_session_document(
            edits in prop::collection::vec(
                (prop::bool::ANY, 0..KEYS.len(), 0u32..=1000, prop::bool::ANY),
                1..6,
            )
        ) {
            let f = shot();
            let mut s = f.open("shot.rig");
            let batch: Vec<Edit> = edits
                .iter()
                .map(|&(rim, k, milli, drop)| {
                    let name = if rim { "rim" } else { "key" };
                    if drop {
                        remove(name, KEYS[k])
                    } else {
                        light(name, KEYS[k], &format!("{}", f64::from(milli) / 1000.0))
                    }
                })
                .collect();
            let doc = s.apply(&batch).unwrap().clone();
            s.save().unwrap();
            prop_assert_eq!(&lightrig_rig::load(&f.path("shot.rig")).unwrap(), &doc);
            for (name, old) in [("shot.rig", SHOT), ("base.rig", BASE)] {
                prop_assert!(keeps_other_lines(old, &f.read(name), &KEYS), "{}", f.read(name));
            }
            // The last edit of each key wins.
            for (rim, k, milli, drop) in edits.iter().rev() {
                let light = &doc.lights[usize::from(*rim)];
                if KEYS[*k] == "intensity" {
                    let want = if *drop { None } else { Some(*milli as f32 / 1000.0) };
                    if let Some(want) = want {
                        prop_assert_eq!(light.params.intensity, want);
                    }
                    break;
                }
            }
            prop_assert_eq!(f.listing(), vec!["base.rig", "shot.rig"]);
        }
    }
}
