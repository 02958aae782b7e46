//! BRDF models: non-negative, reciprocal, and energy-conserving (white furnace: directional
//! albedo at most 1, by numerical integration over the hemisphere).

use glam::Vec3;
use shadingmap::brdf::{BlinnPhong, BrdfModel, Ggx, Lambert, ModifiedPhong};

fn models() -> Vec<BrdfModel> {
    let mut models = vec![BrdfModel::Lambert(Lambert { albedo: 1.0 })];
    for exponent in [0.0, 1.0, 5.0, 60.0, 500.0] {
        for (diffuse, specular) in [(0.0, 1.0), (0.5, 0.5), (1.0, 0.0)] {
            models.push(BrdfModel::ModifiedPhong(ModifiedPhong {
                diffuse,
                specular,
                exponent,
            }));
            models.push(BrdfModel::BlinnPhong(BlinnPhong {
                diffuse,
                specular,
                exponent,
            }));
        }
    }
    for roughness in [0.05, 0.2, 0.5, 1.0] {
        for (f0, diffuse) in [(0.04, 1.0), (1.0, 0.0), (0.5, 1.0)] {
            models.push(BrdfModel::Ggx(Ggx {
                roughness,
                f0,
                diffuse,
            }));
        }
    }
    models
}

fn direction(theta_deg: f32, phi_deg: f32) -> Vec3 {
    let (theta, phi) = (theta_deg.to_radians(), phi_deg.to_radians());
    Vec3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    )
}

/// Directional albedo: the integral of f_r(w_o, w_i) cos(theta_o) over the hemisphere, by the
/// midpoint rule in (cos theta, phi), which makes the cosine weight uniform.
fn directional_albedo(model: &BrdfModel, light: Vec3, steps: usize) -> f64 {
    let mut sum = 0.0f64;
    for i in 0..steps {
        let cos_theta = (i as f64 + 0.5) / steps as f64;
        let sin_theta = (1.0 - cos_theta * cos_theta).sqrt();
        for j in 0..steps * 2 {
            let phi = (j as f64 + 0.5) / (steps * 2) as f64 * std::f64::consts::TAU;
            let view = Vec3::new(
                (sin_theta * phi.cos()) as f32,
                (sin_theta * phi.sin()) as f32,
                cos_theta as f32,
            );
            // d omega = d(cos theta) d phi; the cos(theta_o) weight is the cosine itself.
            sum += model.evaluate(view, light) as f64 * cos_theta;
        }
    }
    sum * (1.0 / steps as f64) * (std::f64::consts::TAU / (steps * 2) as f64)
}

#[test]
fn every_model_is_non_negative_and_finite() {
    for model in models() {
        for theta_o in [0.0, 30.0, 60.0, 85.0, 89.9] {
            for theta_i in [0.0, 20.0, 45.0, 80.0, 89.9] {
                for phi in [0.0, 90.0, 180.0, 250.0] {
                    let value = model.evaluate(direction(theta_o, 0.0), direction(theta_i, phi));
                    assert!(value.is_finite() && value >= 0.0, "{model}: {value}");
                }
            }
        }
        // Below the horizon there is no reflection.
        assert_eq!(
            model.evaluate(direction(30.0, 0.0), direction(100.0, 0.0)),
            0.0
        );
    }
}

#[test]
fn every_model_is_reciprocal() {
    for model in models() {
        for (a, b) in [
            (direction(10.0, 0.0), direction(50.0, 120.0)),
            (direction(70.0, 30.0), direction(20.0, 200.0)),
            (direction(85.0, 0.0), direction(85.0, 180.0)),
            (direction(0.0, 0.0), direction(60.0, 0.0)),
        ] {
            let forward = model.evaluate(a, b);
            let backward = model.evaluate(b, a);
            let scale = forward.abs().max(backward.abs()).max(1e-3);
            assert!(
                (forward - backward).abs() <= 1e-4 * scale,
                "{model}: f(a, b) = {forward}, f(b, a) = {backward}"
            );
        }
    }
}

#[test]
fn no_model_reflects_more_light_than_arrives() {
    for model in models() {
        for theta_i in [0.0, 30.0, 60.0, 80.0, 89.0] {
            let albedo = directional_albedo(&model, direction(theta_i, 0.0), 400);
            assert!(
                albedo <= 1.0 + 5e-3,
                "{model} at theta_i {theta_i}: directional albedo {albedo:.4}"
            );
        }
    }
}

#[test]
fn lambert_and_normalized_phong_integrate_to_their_albedo() {
    let white = BrdfModel::Lambert(Lambert { albedo: 1.0 });
    let albedo = directional_albedo(&white, direction(40.0, 0.0), 200);
    assert!((albedo - 1.0).abs() < 1e-3, "{albedo}");
    // At normal incidence the modified Phong lobe lies wholly above the horizon: its
    // normalization makes the integral exactly k_s.
    let phong = BrdfModel::ModifiedPhong(ModifiedPhong {
        diffuse: 0.0,
        specular: 1.0,
        exponent: 20.0,
    });
    let albedo = directional_albedo(&phong, direction(0.0, 0.0), 400);
    assert!((albedo - 1.0).abs() < 5e-3, "{albedo}");
}
