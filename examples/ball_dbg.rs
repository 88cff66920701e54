//! Scratch: ball on trimesh.
use rapier3d::prelude::*;
fn main() {
    let s = keel::spec::validate::load_ship(std::path::Path::new("specs/vesseljs/barge.json"))
        .unwrap()
        .with_mesh_refinement(1);
    let m = s.mesh();
    let mut w = PhysicsWorld::new();
    w.gravity = Vector::new(0.0, 0.0, -9.81);
    let rb = w.bodies.insert(RigidBodyBuilder::fixed().build());
    let verts: Vec<Vector> = m
        .vertices
        .iter()
        .map(|v| Vector::new(v.x as f32, v.y as f32, v.z as f32))
        .collect();
    let c = ColliderBuilder::trimesh(verts, m.triangles.clone())
        .unwrap()
        .density(0.0)
        .collision_groups(InteractionGroups::new(
            Group::from_bits_truncate(1 << 1),
            Group::ALL,
            InteractionTestMode::And,
        ))
        .build();
    w.colliders.insert_with_parent(c, rb, &mut w.bodies);
    let ball = w.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(10.0, 3.0, 6.0))
            .build(),
    );
    w.colliders.insert_with_parent(
        ColliderBuilder::ball(1.0)
            .mass(20000.0)
            .collision_groups(InteractionGroups::new(
                Group::from_bits_truncate(1 << 31),
                Group::from_bits_truncate(!1u32 & !(1u32 << 31)),
                InteractionTestMode::And,
            ))
            .build(),
        ball,
        &mut w.bodies,
    );
    for k in 0..300 {
        w.step();
        if k % 30 == 0 {
            println!("{:?}", w.bodies[ball].translation());
        }
    }
}
