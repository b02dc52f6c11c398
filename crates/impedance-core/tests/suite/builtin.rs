//! Every built-in robot's ready pose has one entry per joint and lies inside its limits.
#![cfg(feature = "builtin")]

use impedance_core::{builtin, Model};

#[test]
fn ready_poses_fit_their_robots() {
    assert_eq!(builtin::names(), builtin::READY.map(|(n, _)| n));
    for name in builtin::names() {
        let m = Model::builtin(name).unwrap();
        let q = builtin::ready_pose(name).unwrap();
        assert_eq!(q.len(), m.nv(), "{name}");
        for (j, x) in m.joints().iter().zip(q) {
            let l = j.limits();
            assert!(
                l.lower <= *x && *x <= l.upper,
                "{name} {}: {x} outside [{}, {}]",
                j.name(),
                l.lower,
                l.upper
            );
        }
    }
    // The reason: zeros are outside the Panda's joint 4 limits.
    let panda = Model::builtin("franka_panda").unwrap();
    assert!(panda.joints()[3].limits().upper < 0.0);
}
