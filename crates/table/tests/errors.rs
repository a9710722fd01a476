//! Malformed tables are refused with the typed error naming the row and the column: duplicate
//! pose, unsorted rows, ragged grid, fewer than 4 twist points per period, a gap in the period,
//! non-finite value, α not starting at 0. The FEM validation table's layout (a full twist slice
//! at α = 0 and 30°, single poses at α = 10° and 20°) is ragged.

use rmct_table::{Error, TableLaw, TablePose};

fn slice(alpha_deg: f64, theta_deg: f64, twists_deg: &[f64]) -> Vec<TablePose> {
    twists_deg
        .iter()
        .map(|&d| {
            let t = 0.2 * (4.0 * d.to_radians()).sin();
            TablePose::new(
                alpha_deg.to_radians(),
                theta_deg.to_radians(),
                d.to_radians(),
                -t,
                t,
            )
        })
        .collect()
}

const HALF: [f64; 10] = [0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0];

#[test]
fn each_malformed_table_gets_its_error() {
    let good = [slice(0.0, 0.0, &HALF), slice(30.0, 0.0, &HALF)].concat();
    assert!(TableLaw::new(&good, 4).is_ok());

    // a finite torque no coupling has, whose splines would overflow
    let mut huge = good.clone();
    huge[0].motor_nm = 1e308;
    assert_eq!(
        TableLaw::new(&huge, 4).unwrap_err(),
        Error::Magnitude {
            row: 0,
            column: "motor_torque_nm",
            value: 1e308,
            max: rmct_table::grid::MAX_TORQUE_NM
        }
    );
    huge[0].motor_nm = good[0].motor_nm;
    huge[7].propeller_nm = -2e6;
    assert!(matches!(
        TableLaw::new(&huge, 4),
        Err(Error::Magnitude {
            row: 7,
            column: "propeller_torque_nm",
            ..
        })
    ));

    let mut dup = good.clone();
    dup.insert(3, dup[2]);
    assert_eq!(
        TableLaw::new(&dup, 4).unwrap_err(),
        Error::Duplicate { row: 3, first: 2 }
    );

    let mut unsorted = good.clone();
    unsorted.swap(4, 5);
    assert_eq!(
        TableLaw::new(&unsorted, 4).unwrap_err(),
        Error::Unsorted {
            row: 5,
            column: "twist_deg"
        }
    );

    let ragged = [slice(0.0, 0.0, &HALF), slice(30.0, 0.0, &HALF[..9])].concat();
    assert!(matches!(
        TableLaw::new(&ragged, 4).unwrap_err(),
        Error::Ragged { row: 10, .. }
    ));

    let few = slice(0.0, 0.0, &[0.0, 45.0]);
    let e = TableLaw::new(&few, 4).unwrap_err();
    assert!(e.to_string().contains("need at least 4"), "{e}");
    let few_full = slice(0.0, 0.0, &[0.0, 30.0, 60.0]);
    let e = TableLaw::new(&few_full, 4).unwrap_err();
    assert!(e.to_string().contains("3 twist point(s) per period"), "{e}");

    // a quarter period at θh = 0 is neither a full period nor the mirrored half
    let gap = slice(0.0, 0.0, &[0.0, 5.0, 10.0, 15.0, 20.0]);
    let e = TableLaw::new(&gap, 4).unwrap_err();
    assert!(e.to_string().contains("leave a gap of 70 deg"), "{e}");
    // half a period at θh = 10° cannot be mirrored
    let e = TableLaw::new(&slice(0.0, 10.0, &HALF), 4).unwrap_err();
    assert!(e.to_string().contains("half a period [0, 45] deg"), "{e}");

    let mut nan = good.clone();
    nan[7].propeller_nm = f64::NAN;
    assert!(matches!(
        TableLaw::new(&nan, 4).unwrap_err(),
        Error::NonFinite {
            row: 7,
            column: "propeller_torque_nm",
            ..
        }
    ));

    let e = TableLaw::new(&slice(10.0, 0.0, &HALF), 4).unwrap_err();
    assert!(e.to_string().contains("first alpha node must be 0"), "{e}");
    assert_eq!(TableLaw::new(&[], 4).unwrap_err(), Error::Empty);
    assert_eq!(TableLaw::new(&good, 5).unwrap_err(), Error::PoleCount(5));
}

#[test]
fn fem_validation_layout_is_ragged_and_names_the_incomplete_slice() {
    // the layout of the 24 FEM poses (values are irrelevant here)
    let mut poses = [slice(0.0, 0.0, &HALF), slice(30.0, 0.0, &HALF)].concat();
    poses.extend(slice(30.0, 22.5, &[10.0]));
    poses.extend(slice(30.0, 45.0, &[10.0]));
    poses.extend(slice(10.0, 0.0, &[20.0]));
    poses.extend(slice(20.0, 0.0, &[20.0]));
    let e = TableLaw::new(&poses, 4).unwrap_err();
    assert_eq!(
        e.to_string(),
        "row 22: ragged grid: alpha = 10 deg, theta_h = 0 deg has twist nodes [20] deg, alpha = 0 deg, theta_h = 0 deg has [0, 5, 10, …, 45] deg (10 nodes)"
    );
    // its two complete slices are a valid table
    assert!(TableLaw::new(&poses[..20], 4).is_ok());
}
