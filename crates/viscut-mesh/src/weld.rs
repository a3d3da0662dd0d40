//! Welding duplicated vertices: a hash grid of cell size ε, each vertex merged into the
//! first earlier vertex within ε (searching the 27 cells around it). Deterministic: the
//! representative of a group is its lowest-index vertex.

use std::collections::HashMap;

use glam::Vec3;

/// Returns (old → new index, the old index kept for each new vertex).
pub(crate) fn weld(p: &[Vec3], eps: f32) -> (Vec<u32>, Vec<u32>) {
    let mut map = vec![0u32; p.len()];
    let mut kept: Vec<u32> = Vec::new();
    if eps <= 0.0 {
        // Exact duplicates only.
        let mut seen: HashMap<[u32; 3], u32> = HashMap::new();
        for (i, v) in p.iter().enumerate() {
            let key = [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
            let id = *seen.entry(key).or_insert_with(|| {
                kept.push(i as u32);
                kept.len() as u32 - 1
            });
            map[i] = id;
        }
        return (map, kept);
    }
    let cell = |v: Vec3| -> [i64; 3] {
        [
            (v.x / eps).floor() as i64,
            (v.y / eps).floor() as i64,
            (v.z / eps).floor() as i64,
        ]
    };
    let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    for (i, v) in p.iter().enumerate() {
        let c = cell(*v);
        let mut found: Option<u32> = None;
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    for &k in grid
                        .get(&[c[0] + dx, c[1] + dy, c[2] + dz])
                        .into_iter()
                        .flatten()
                    {
                        if p[kept[k as usize] as usize].distance(*v) <= eps
                            && found.is_none_or(|f| k < f)
                        {
                            found = Some(k);
                        }
                    }
                }
            }
        }
        map[i] = found.unwrap_or_else(|| {
            kept.push(i as u32);
            let k = kept.len() as u32 - 1;
            grid.entry(c).or_default().push(k);
            k
        });
    }
    (map, kept)
}
