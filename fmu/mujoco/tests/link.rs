use mujoco_rs::prelude::*;
#[test]
    fn smoke() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/two_link_arm.xml");
        let m = MjModel::from_xml(path).unwrap();
        let mut d = MjData::new(&m);
        d.qpos_mut().copy_from_slice(&[0.0, 1.0]);
        d.qvel_mut().copy_from_slice(&[3.0, 0.0]);
        let t = std::time::Instant::now();
        for _ in 0..100000 { d.step(); }
        println!("{:?} {:?} {:?} {:?}", d.qpos(), d.qvel(), t.elapsed(), m.state_size(MjtState::mjSTATE_INTEGRATION as u32));
    }
