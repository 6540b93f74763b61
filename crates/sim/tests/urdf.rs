//! The URDF loader rejects trees the simulator cannot drive, naming the link or joint.

use std::path::Path;

use airride_sim::articulation::{Articulation, JointKind};

fn parse(text: &str) -> Result<Articulation, String> {
    Articulation::parse(Path::new("car.urdf"), text).map_err(|e| e.to_string())
}

const LINK: &str = r#"<inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#;

fn two_links(joint: &str, child_inertial: &str) -> String {
    format!(
        r#"<robot name="r"><link name="a">{LINK}</link><link name="b">{child_inertial}</link>{joint}</robot>"#
    )
}

#[test]
fn the_bundled_sedan_has_eleven_links_and_ten_joints() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../urdf/sedan.urdf");
    let a = Articulation::load(&path).expect("valid");
    assert_eq!(a.links.len(), 11);
    assert_eq!(a.joints.len(), 10);
    assert_eq!(a.links[a.root].name, "chassis");
    let total: f64 = a.links.iter().map(|l| l.mass_kg).sum();
    assert!(
        (total - 2300.0).abs() < 1e-9,
        "2100 kg sprung + 4 × 50 kg unsprung"
    );
    let prismatic = a
        .joints
        .iter()
        .filter(|j| matches!(j.kind, JointKind::Prismatic { .. }))
        .count();
    assert_eq!(prismatic, 4);
    // Parents come before children.
    for (i, j) in a.joints.iter().enumerate() {
        if let Some(p) = a.parent_joint(j.parent) {
            assert!(p < i, "joint {} before its parent joint", j.name);
        }
    }
}

#[test]
fn a_joint_naming_a_missing_link_is_an_error() {
    let joint = r#"<joint name="j" type="fixed"><parent link="a"/><child link="ghost"/></joint>"#;
    let e = parse(&two_links(joint, LINK)).unwrap_err();
    assert!(
        e.contains("car.urdf") && e.contains("`j`") && e.contains("`ghost`"),
        "{e}"
    );
}

#[test]
fn a_massless_link_is_an_error() {
    let joint = r#"<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>"#;
    let e = parse(&two_links(joint, "")).unwrap_err();
    assert!(e.contains("link `b` has mass 0"), "{e}");
    let negative = LINK.replace("value=\"10\"", "value=\"-3\"");
    let e = parse(&two_links(joint, &negative)).unwrap_err();
    assert!(e.contains("link `b` has mass -3"), "{e}");
}

#[test]
fn an_unphysical_inertia_is_an_error() {
    let joint = r#"<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>"#;
    let bad = LINK.replace("izz=\"1\"", "izz=\"5\"");
    let e = parse(&two_links(joint, &bad)).unwrap_err();
    assert!(e.contains("link `b`") && e.contains("inertia"), "{e}");
}

#[test]
fn a_prismatic_joint_without_limits_is_an_error() {
    let joint = r#"<joint name="s" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>"#;
    let e = parse(&two_links(joint, LINK)).unwrap_err();
    assert!(e.contains("joint `s` needs a <limit>"), "{e}");
}

#[test]
fn two_roots_and_malformed_xml_are_errors() {
    let e = parse(&two_links("", LINK)).unwrap_err();
    assert!(e.contains("2 separate trees"), "{e}");
    let e = parse("<robot name=\"r\"><link name=\"a\">").unwrap_err();
    assert!(e.contains("not a valid URDF"), "{e}");
}
