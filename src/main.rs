fn main() {
    let gpu = mps_wheel::gpu::Gpu::new().unwrap();
    println!("{}", gpu.describe());
    let (s, _) = mps_wheel::scenario::load(&std::env::args().nth(1).unwrap(), &[]).unwrap();
    let init = mps_wheel::scenario::InitialState::build(&s);
    println!(
        "fluid {} wall {} wheel {}",
        init.count(mps_wheel::particle::Kind::Fluid),
        init.count(mps_wheel::particle::Kind::Wall),
        init.count(mps_wheel::particle::Kind::Wheel)
    );
    let mut sim = mps_wheel::sim::Simulation::new(&gpu, &init, &s.physics).unwrap();
    use mps_wheel::sim::Pass;
    sim.set_dt(&gpu.queue, 5e-4);
    if std::env::var("PROF").is_ok() {
        for p in [
            Pass::Predict,
            Pass::Grid,
            Pass::Collision,
            Pass::Pressure,
            Pass::PressureGradient,
        ] {
            let t = std::time::Instant::now();
            let mut enc = gpu.device.create_command_encoder(&Default::default());
            for _ in 0..20 {
                sim.encode_pass(&mut enc, p);
            }
            gpu.queue.submit([enc.finish()]);
            gpu.device
                .poll(wgpu::PollType::wait_indefinitely())
                .unwrap();
            println!("{p:?}: {:.2} ms", t.elapsed().as_secs_f64() * 1000.0 / 20.0);
        }
        return;
    }
    let mut max_speed = 0.0;
    for frame in 0..s.time.frames {
        let (n, dt) = mps_wheel::physics::frame_substeps(&s.time, &sim.constants, max_speed);
        sim.set_dt(&gpu.queue, dt);
        let t = std::time::Instant::now();
        let mut enc = gpu.device.create_command_encoder(&Default::default());
        for _ in 0..n {
            sim.encode_step(&mut enc);
        }
        sim.encode_frame_stats(&mut enc);
        gpu.queue.submit([enc.finish()]);
        let st = sim.read_frame_stats(&gpu.device);
        max_speed = st.max_speed as f64;
        println!(
            "frame {frame} n {n} dt {dt:.2e} {:?} {:.3}s",
            st,
            t.elapsed().as_secs_f64()
        );
    }
}
