//! The bundled models are exactly what the generator writes.

#[path = "../examples/make_models.rs"]
mod make_models;

use std::path::{Path, PathBuf};

fn files(root: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut todo = vec![root.join("meshes"), root.join("urdf")];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                todo.push(p);
            } else {
                out.push(p.strip_prefix(root).unwrap().to_path_buf());
            }
        }
    }
    out.sort();
    out
}

#[test]
fn generator_reproduces_the_bundled_models_byte_for_byte() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let tmp = std::env::temp_dir().join(format!("ndbg-models-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    make_models::write_all(&tmp);
    let (ours, theirs) = (files(repo), files(&tmp));
    assert_eq!(
        ours, theirs,
        "the generator writes other files than are committed"
    );
    for f in ours {
        assert!(
            std::fs::read(repo.join(&f)).unwrap() == std::fs::read(tmp.join(&f)).unwrap(),
            "{} differs",
            f.display()
        );
    }
}
