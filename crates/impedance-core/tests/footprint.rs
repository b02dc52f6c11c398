//! The memory footprint of `Model` and `Data` stated in crates/impedance-core/README.md (for microcontroller
//! users sizing a build): inline bytes (`size_of`) and, with feature `alloc` (which `std`
//! implies), the bytes of the arrays they box once when made. A change of layout must update
//! the README's table and this one.

mod common;

use impedance_core::{Data, MAX_NV};

#[global_allocator]
static GLOBAL: common::Counting = common::Counting;

/// `(MAX_NV, alloc, Model inline, Model boxed, Data inline, Data boxed)` [bytes], as in the
/// README's table.
const DOCUMENTED: [(usize, bool, usize, usize, usize, usize); 5] = [
    (16, false, 17_264, 0, 25_160, 0),
    (32, false, 34_160, 0, 62_280, 0),
    (64, false, 67_952, 0, 173_384, 0),
    (16, true, 384, 16_896, 1_096, 24_192),
    (64, true, 384, 67_584, 3_016, 170_496),
];

#[test]
fn model_and_data_take_the_documented_bytes() {
    let model = common::random_chain(1, 7);
    let before = common::allocated_bytes();
    let copy = model.clone();
    let model_boxed = common::allocated_bytes() - before;
    let data_boxed = {
        let before = common::allocated_bytes();
        let _data = Data::new(&copy);
        common::allocated_bytes() - before
    };
    let alloc = cfg!(feature = "alloc");
    let got = (
        MAX_NV,
        alloc,
        core::mem::size_of_val(&model),
        model_boxed,
        core::mem::size_of::<Data>(),
        data_boxed,
    );
    println!("{got:?}");
    let row = DOCUMENTED
        .iter()
        .find(|r| r.0 == MAX_NV && r.1 == alloc)
        .expect("a documented configuration");
    assert_eq!(
        *row, got,
        "update crates/impedance-core/README.md's footprint table and this test"
    );
}
