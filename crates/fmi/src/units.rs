//! The unit catalog: every unit a variable table may use, with its SI base-unit exponents and
//! display units, so that `UnitDefinitions` is generated, never hand-written, and a table that
//! uses an undeclared unit fails validation (fmpy rejects such an FMU).

/// Exponents of the SI base units (and `rad`, which FMI 2.0 lists as a base unit).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BaseUnit {
    pub kg: i8,
    pub m: i8,
    pub s: i8,
    pub rad: i8,
}

/// A display unit: `display = factor * value + offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DisplayUnit {
    pub name: &'static str,
    pub factor: f64,
    pub offset: f64,
}

/// One `<Unit>` of `UnitDefinitions`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitDef {
    pub name: &'static str,
    pub base: BaseUnit,
    pub display: &'static [DisplayUnit],
}

const RAD_TO_DEG: f64 = 180.0 / std::f64::consts::PI;
const DEG: &[DisplayUnit] = &[DisplayUnit {
    name: "deg",
    factor: RAD_TO_DEG,
    offset: 0.0,
}];
const DEG_PER_S: &[DisplayUnit] = &[DisplayUnit {
    name: "deg/s",
    factor: RAD_TO_DEG,
    offset: 0.0,
}];
const PER_DEG: &[DisplayUnit] = &[DisplayUnit {
    name: "1/deg",
    factor: 1.0 / RAD_TO_DEG,
    offset: 0.0,
}];
const RAD_PER_M_DISPLAY: &[DisplayUnit] = &[DisplayUnit {
    name: "deg/m",
    factor: RAD_TO_DEG,
    offset: 0.0,
}];

const fn base(kg: i8, m: i8, s: i8, rad: i8) -> BaseUnit {
    BaseUnit { kg, m, s, rad }
}

const fn unit(name: &'static str, base: BaseUnit, display: &'static [DisplayUnit]) -> UnitDef {
    UnitDef {
        name,
        base,
        display,
    }
}

/// All known units, in the order `UnitDefinitions` lists them.
pub const CATALOG: &[UnitDef] = &[
    unit("1", base(0, 0, 0, 0), &[]),
    unit("rad", base(0, 0, 0, 1), DEG),
    unit("rad/s", base(0, 0, -1, 1), DEG_PER_S),
    unit("1/rad", base(0, 0, 0, -1), PER_DEG),
    unit("rad/m", base(0, -1, 0, 1), RAD_PER_M_DISPLAY),
    unit("rad/(m.s)", base(0, -1, -1, 1), &[]),
    unit("m", base(0, 1, 0, 0), &[]),
    unit("m2", base(0, 2, 0, 0), &[]),
    unit("m/s", base(0, 1, -1, 0), &[]),
    unit("m/s2", base(0, 1, -2, 0), &[]),
    unit("s", base(0, 0, 1, 0), &[]),
    unit("1/s", base(0, 0, -1, 0), &[]),
    unit("1/s2", base(0, 0, -2, 0), &[]),
    unit("Hz", base(0, 0, -1, 0), &[]),
    unit("kg", base(1, 0, 0, 0), &[]),
    unit("kg/m3", base(1, -3, 0, 0), &[]),
    unit("kg.m2", base(1, 2, 0, 0), &[]),
    unit("N", base(1, 1, -2, 0), &[]),
    unit("N.m", base(1, 2, -2, 0), &[]),
    unit("W", base(1, 2, -3, 0), &[]),
];

/// Looks a unit up by name.
pub fn lookup(name: &str) -> Option<&'static UnitDef> {
    CATALOG.iter().find(|u| u.name == name)
}
