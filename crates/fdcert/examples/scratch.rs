use fdcert::examples::pitot::*;
use fdcert::faultchain::*;
fn main() {
    let horizon = 24000;
    let ex = PAPER;
    let model = ex.model(horizon).unwrap();
    let det = Detector {
        system: &model.system,
        known: 0..2,
        noise: 2..4,
        fault: 4..6,
        x0: model.x0.clone(),
        known_input: model.known_input.clone(),
    };
    let comps = ex.components().unwrap();
    let ths = [Threshold::Constant(2.0), Threshold::Constant(3.5), Threshold::Constant(5.0)];
    for &k in &[1200usize, 4800, 12000] {
        let t0 = std::time::Instant::now();
        let a = analyze(&det, &comps, &ths, &[k], Algorithm::Superposition, None).unwrap();
        println!("k={k} ({:?}) mean {:.4e} std {:.4e} p_h1 {:.4e}", t0.elapsed(), a.mean[0], a.std[0], a.p_h1[0]);
        for s in &a.thresholds {
            println!("   {:?}: {:?}", s.threshold, s.steps[0]);
        }
    }
}
