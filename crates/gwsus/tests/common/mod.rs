//! Model texts shared by the integration tests.

/// One 10 kg stage on four mirrored steel wires (150 um radius, 0.4 m),
/// each on an 800 N/m blade with loss 1e-4; `blade_extra` is appended
/// inside the blade table (e.g. `, direction = [0, 0, 1]`). Frame: x L,
/// y T, z V (up).
pub fn one_stage_on_blades(elements: &str, blade_extra: &str) -> String {
    format!(
        r#"
[model]
name = "one stage on blades"
elements = "{elements}"
[[body]]
name = "m"
mass = "10 kg"
shape = {{ box = {{ x = "0.1 m", y = "0.2 m", z = "0.1 m" }} }}
[[element]]
name = "w"
mirror = ["x", "y"]
top = {{ body = "ground", at = ["10 mm", "50 mm", "0.401 m"] }}
bottom = {{ body = "m", at = ["10 mm", "50 mm", "1 mm"] }}
section = [ {{ length = "0.4 m", material = "steel-c85", fibre = {{ radius = "150 um" }} }} ]
blade = {{ stiffness = "800 N/m", loss = 1e-4{blade_extra} }}
"#
    )
}
