//! Statistics of the bench: medians of the timings, and how far apart the methods'
//! colours and images are (they compute the same sums in different orders, so anything
//! beyond rounding is a bug in one of them).

use glam::Vec3;

use crate::PerMethod;

/// The median of `v` (the mean of the two middle values for an even count), NaN for none.
pub fn median(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let m = s.len() / 2;
    if s.len() % 2 == 1 {
        s[m]
    } else {
        0.5 * (s[m - 1] + s[m])
    }
}

/// The median of counts.
pub fn median_count(v: &[usize]) -> f64 {
    median(&v.iter().map(|&m| m as f64).collect::<Vec<_>>())
}

/// `max` raised to the largest colour difference between `a` and `b`, vertex by vertex,
/// over `scale`.
pub fn max_colour_difference(max: f64, a: &[Vec3], b: &[Vec3], scale: f64) -> f64 {
    let mut max = max;
    for (x, y) in a.iter().zip(b) {
        max = max.max((*x - *y).length() as f64 / scale);
    }
    max
}

/// The largest colour difference between any two methods, over `scale`.
pub fn max_pairwise_difference(colours: &PerMethod<Vec<Vec3>>, scale: f64) -> f64 {
    let all: Vec<&Vec<Vec3>> = colours.values().collect();
    let mut max = 0.0f64;
    for (a, ca) in all.iter().enumerate() {
        for cb in &all[a + 1..] {
            max = max_colour_difference(max, ca, cb, scale);
        }
    }
    max
}

/// `max` raised to the largest colour difference between ours and either other
/// method, over `scale`.
pub fn max_difference_to_ours(max: f64, colours: &PerMethod<Vec<Vec3>>, scale: f64) -> f64 {
    let mut max = max;
    for f in [&colours.baseline, &colours.paper] {
        max = max_colour_difference(max, f, &colours.ours, scale);
    }
    max
}

/// The largest difference, in 8-bit levels, between ours and either other method's
/// image (0 for empty images).
pub fn max_image_difference(images: &PerMethod<Vec<u8>>) -> u8 {
    [&images.baseline, &images.paper]
        .into_iter()
        .flat_map(|a| a.iter().zip(&images.ours).map(|(x, y)| x.abs_diff(*y)))
        .max()
        .unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians_of_odd_and_even_counts() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), 2.5);
        assert_eq!(median(&[7.0]), 7.0);
        assert!(median(&[]).is_nan());
        assert_eq!(median_count(&[10, 30, 20, 40]), 25.0);
        // The input is not reordered.
        let v = [3.0, 1.0, 2.0];
        median(&v);
        assert_eq!(v, [3.0, 1.0, 2.0]);
    }

    fn colours(b: f32, p: f32, o: f32) -> PerMethod<Vec<Vec3>> {
        PerMethod {
            baseline: vec![Vec3::ZERO, Vec3::splat(b)],
            paper: vec![Vec3::ZERO, Vec3::splat(p)],
            ours: vec![Vec3::ZERO, Vec3::splat(o)],
        }
    }

    #[test]
    fn colour_differences_are_over_the_scale() {
        let c = colours(0.0, 0.0, 0.0);
        assert_eq!(max_pairwise_difference(&c, 1.0), 0.0);
        // Only x differs: |(3, 0, 0) − (1, 0, 0)| = 2.
        let mut c = colours(0.0, 0.0, 0.0);
        c.baseline[1] = Vec3::new(3.0, 0.0, 0.0);
        c.paper[1] = Vec3::new(1.0, 0.0, 0.0);
        assert_eq!(max_pairwise_difference(&c, 2.0), 1.5);
        assert_eq!(max_difference_to_ours(0.0, &c, 2.0), 1.5);
        // The running maximum is kept when larger.
        assert_eq!(max_difference_to_ours(4.0, &c, 2.0), 4.0);
        // The paper against the baseline counts pairwise, not against ours.
        c.ours[1] = Vec3::new(2.0, 0.0, 0.0);
        assert_eq!(max_pairwise_difference(&c, 1.0), 2.0);
        assert_eq!(max_difference_to_ours(0.0, &c, 1.0), 1.0);
    }

    #[test]
    fn image_differences_are_against_ours() {
        let images = PerMethod {
            baseline: vec![10, 20, 30],
            paper: vec![10, 22, 30],
            ours: vec![11, 20, 30],
        };
        assert_eq!(max_image_difference(&images), 2);
        let same = PerMethod {
            baseline: vec![5],
            paper: vec![5],
            ours: vec![5],
        };
        assert_eq!(max_image_difference(&same), 0);
        assert_eq!(max_image_difference(&PerMethod::default()), 0);
    }
}
