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

/// Issue 14: headers that promise more than their file holds aborted on allocation;
/// maps of the wrong shape, NaN and negative texels.
#[test]
fn headers_that_lie_about_their_size_are_refused_before_allocating() {
    use viscut_render::envmap::{EnvFormat, decode_envmap};
    let d = tempfile::tempdir().unwrap();
    let mut big = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 100000\n".to_vec();
    big.extend(std::iter::repeat_n(0x80u8, 5000));
    let p = d.path().join("big.hdr");
    std::fs::write(&p, &big).unwrap();
    let e = load_envmap(&p).unwrap_err().to_string();
    assert!(
        e.contains("big.hdr") && e.contains("100000 × 100000"),
        "{e}"
    );
    let flat = |w: usize, h: usize, rgbe: [u8; 4]| {
        let mut b = format!("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {h} +X {w}\n").into_bytes();
        for _ in 0..w * h {
            b.extend_from_slice(&rgbe);
        }
        b
    };
    // 1 × 1 is not equirectangular; 2 × 1 is.
    let e = decode_envmap(&flat(1, 1, [128, 128, 128, 129]), EnvFormat::Hdr).unwrap_err();
    assert!(e.contains("twice as wide"), "{e}");
    let m = decode_envmap(&flat(2, 1, [128, 128, 128, 129]), EnvFormat::Hdr).unwrap();
    assert_eq!((m.map.width(), m.map.height()), (2, 1));
    assert!(m.encoding.contains("Radiance"));
    // An EXR whose data window claims 200000 × 100000 texels.
    let mut img = viscut_render::raster::HdrImage::new(4, 2);
    img.pixels[3] = [-0.5, 1.0, f32::NAN];
    let exr = d.path().join("nan.exr");
    viscut_render::image_io::write_exr(&exr, &img).unwrap();
    let e = load_envmap(&exr).unwrap_err().to_string();
    assert!(e.contains("nan.exr") && e.contains("not finite"), "{e}");
    img.pixels[3] = [-0.5, 1.0, 2.0];
    viscut_render::image_io::write_exr(&exr, &img).unwrap();
    let m = load_envmap(&exr).unwrap();
    assert_eq!(m.warnings.len(), 1, "{:?}", m.warnings);
    assert!(
        m.warnings[0].contains("clamped 1 negative values"),
        "{:?}",
        m.warnings
    );
    assert!(
        !m.encoding.contains("compression compression"),
        "{}",
        m.encoding
    );
    let mut bytes = std::fs::read(&exr).unwrap();
    let key = b"dataWindow\0box2i\0";
    let at = bytes.windows(key.len()).position(|x| x == key).unwrap() + key.len() + 4;
    bytes[at + 8..at + 12].copy_from_slice(&199_999i32.to_le_bytes());
    bytes[at + 12..at + 16].copy_from_slice(&99_999i32.to_le_bytes());
    let e = decode_envmap(&bytes, EnvFormat::Exr).unwrap_err();
    assert!(e.contains("200000 × 100000"), "{e}");
    let dir = d.path().join("folder.hdr");
    std::fs::create_dir(&dir).unwrap();
    let e = load_envmap(&dir).unwrap_err().to_string();
    assert!(e.contains("not a regular file"), "{e}");
}
