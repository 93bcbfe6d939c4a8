//! Property tests of the overlap predicate on pairs whose separation is
//! exact (polyhedra with polyhedra, spheres and spherocylinders with each
//! other): away from the tangency band the verdict is the sign of the
//! separation, and it survives swapping the bodies, negating the
//! quaternion, a common rigid motion of both and a separating-axis hint.

use densest_solids::{
    Archimedean, CONTACT_TOLERANCE, Platonic, Pose, SeparatingAxisHint, Solid, Sphere, Spherocylinder, Vec3,
    overlaps, overlaps_with_hint, separation,
};
use nalgebra::{Quaternion, Translation3, UnitQuaternion};
use proptest::prelude::*;

/// Two families whose members pair exactly: polyhedra, and round bodies.
fn family(k: usize) -> Vec<Solid> {
    if k == 0 {
        vec![
            Solid::Polyhedron(Platonic::Tetrahedron.polyhedron()),
            Solid::Polyhedron(Platonic::Cube.polyhedron()),
            Solid::Polyhedron(Platonic::Octahedron.polyhedron()),
            Solid::Polyhedron(Platonic::Icosahedron.polyhedron()),
            Solid::Polyhedron(Archimedean::TruncatedIcosahedron.polyhedron()),
            Solid::Polyhedron(Archimedean::SnubCube.polyhedron()),
        ]
    } else {
        vec![
            Solid::Sphere(Sphere::new(1.0).unwrap()),
            Solid::Sphere(Sphere::new(0.4).unwrap()),
            Solid::Spherocylinder(Spherocylinder::new(0.0).unwrap()),
            Solid::Spherocylinder(Spherocylinder::new(2.5).unwrap()),
        ]
    }
}

fn rotation(q: [f64; 4]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    #[test]
    fn verdicts_are_the_separations_sign_and_survive_symmetries(
        k in 0..2usize,
        i in 0..6usize,
        j in 0..6usize,
        direction in prop::array::uniform3(-1.0..1.0f64),
        reach in 0.0..1.0f64,
        q in prop::array::uniform4(-1.0..1.0f64),
        motion_q in prop::array::uniform4(-1.0..1.0f64),
        motion_t in prop::array::uniform3(-5.0..5.0f64),
    ) {
        let solids = family(k);
        let (a, b) = (&solids[i % solids.len()], &solids[j % solids.len()]);
        let d = Vec3::from(direction);
        prop_assume!(d.norm() > 0.05 && Quaternion::from(nalgebra::Vector4::from(q)).norm() > 0.05);
        prop_assume!(Quaternion::from(nalgebra::Vector4::from(motion_q)).norm() > 0.05);
        let size = a.circumradius().max(b.circumradius());
        let offset = d.normalize() * reach * (a.circumradius() + b.circumradius()) * 1.05;
        let pose = Pose::from_parts(Translation3::from(offset), rotation(q));
        let delta = separation(a, b, &pose).distance;
        // Away from the band ±τR, by a margin far above rounding.
        prop_assume!(delta.abs() > (CONTACT_TOLERANCE + 1e-9) * size);
        let verdict = overlaps(a, b, &pose);
        prop_assert_eq!(verdict, delta < -CONTACT_TOLERANCE * size, "δ = {}", delta);
        prop_assert_eq!(overlaps(b, a, &pose.inverse()), verdict, "swapped");
        let flipped = Pose::from_parts(pose.translation, UnitQuaternion::new_unchecked(-pose.rotation.into_inner()));
        prop_assert_eq!(overlaps(a, b, &flipped), verdict, "q ↔ −q");
        // Both bodies moved by M: B seen from A is (M·I)⁻¹ · (M·pose).
        let motion = Pose::from_parts(Translation3::from(Vec3::from(motion_t)), rotation(motion_q));
        prop_assert_eq!(overlaps(a, b, &(motion.inverse() * (motion * pose))), verdict, "common motion");
        let mut hint = SeparatingAxisHint::default();
        let nudged = Pose::from_parts(Translation3::from(offset * 1.3), pose.rotation);
        let _ = overlaps_with_hint(a, b, &nudged, &mut hint);
        prop_assert_eq!(overlaps_with_hint(a, b, &pose, &mut hint), verdict, "with a hint");
    }
}
