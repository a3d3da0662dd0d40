//! Map refusals, and reading every shared map.

use viscut_render::envmap::load_envmap;

#[test]
fn bad_maps_are_refused_with_a_reason() {
    let d = tempfile::tempdir().unwrap();
    let write = |n: &str, b: &[u8]| {
        let p = d.path().join(n);
        std::fs::write(&p, b).unwrap();
        p
    };
    for (name, body, want) in [
        ("a.hdr", &b"P6 not radiance"[..], "signature"),
        (
            "b.hdr",
            &b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 8\n\x02\x02"[..],
            "decode",
        ),
        ("c.exr", &b"v/1\x01 this is no exr"[..], "OpenEXR"),
        ("d.png", &b"\x89PNG"[..], "format"),
    ] {
        let p = write(name, body);
        let e = load_envmap(&p).expect_err(name).to_string();
        assert!(
            e.contains(name) && e.to_lowercase().contains(&want.to_lowercase()),
            "{name}: {e}"
        );
    }
    assert!(load_envmap(&d.path().join("missing.hdr")).is_err());
}

#[test]
fn every_shared_map_reads_and_dwab_matches_its_hdr() {
    let Some(dir) = viscut_testkit::data_dir::shared_data() else {
        eprintln!("skipped: ../shared/data is absent");
        return;
    };
    let envs = dir.join("envmaps");
    let mut names: Vec<_> = std::fs::read_dir(&envs)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .collect();
    names.sort();
    for p in &names {
        let l = load_envmap(p).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            (l.map.width(), l.map.height()),
            (1024, 512),
            "{}",
            p.display()
        );
    }
    // The DWAB file is Blender's original of sunset.hdr: same picture up to lossy coding.
    let a = load_envmap(&envs.join("sunset-dwab.exr")).unwrap();
    let b = load_envmap(&envs.join("sunset.hdr")).unwrap();
    assert!(a.encoding.contains("dwab"), "{}", a.encoding);
    let (ia, ib) = (a.map.integral(), b.map.integral());
    for k in 0..3 {
        assert!(
            (ia[k] - ib[k]).abs() / ib[k] < 0.03,
            "channel {k}: {} vs {}",
            ia[k],
            ib[k]
        );
    }
    // PIZ EXR and RGBE of sunrise agree to RGBE's precision.
    let c = load_envmap(&envs.join("sunrise-piz.exr")).unwrap();
    let d = load_envmap(&envs.join("sunrise.hdr")).unwrap();
    let (ic, id) = (c.map.integral(), d.map.integral());
    for k in 0..3 {
        assert!(
            (ic[k] - id[k]).abs() / id[k] < 0.01,
            "channel {k}: {} vs {}",
            ic[k],
            id[k]
        );
    }
    // The sun is there, unclamped.
    let peak = d.map.texels().iter().map(|t| t[0]).fold(0.0f32, f32::max);
    assert!(peak > 1e4, "{peak}");
}
