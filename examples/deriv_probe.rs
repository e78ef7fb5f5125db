use aeroelm::aero::derivatives::extract;
use aeroelm::aero::theodorsen::flat_plate_derivatives;
use aeroelm::store::{StoredModel, format};
fn main() {
    let m = format::decode::<StoredModel>(&std::fs::read("models/flat-plate.aeroelm").unwrap())
        .unwrap()
        .model;
    for amp in [None, Some(0.02)] {
        let ex = extract(&m, &[12.0, 13.4, 15.0], None, amp).unwrap();
        for i in 0..3 {
            let g = ex.table.row(i);
            let w = flat_plate_derivatives(ex.table.reduced_velocity[i]);
            println!(
                "v {:.1} H1 {:.3}/{:.3} H2 {:.3}/{:.3} H3 {:.3}/{:.3} H4 {:.3}/{:.3} A1 {:.3}/{:.3} A2 {:.4}/{:.4} A3 {:.4}/{:.4} A4 {:.4}/{:.4}",
                ex.table.reduced_velocity[i],
                g.H1,
                w.H1,
                g.H2,
                w.H2,
                g.H3,
                w.H3,
                g.H4,
                w.H4,
                g.A1,
                w.A1,
                g.A2,
                w.A2,
                g.A3,
                w.A3,
                g.A4,
                w.A4
            );
        }
    }
}
