//! `POST /v1/stability/ft-zmp`: 6-axis force/torque readings of both feet
//! → each foot's centre of pressure, the combined ZMP and, with μ, the
//! friction-cone check; from JSON or from CSV (one row per sample).

use super::Ctx;
use super::cancel::{Cancel, Cancelled};
use super::kinematics::finite_origin;
use super::limits::MAX_FT_SAMPLES;
use super::limits::{MAX_OUTPUT_VALUES, admit_output, output_values};
use super::memory::Work;
use super::model::Origin;
use super::problem::{Problem, ProblemKind};
use super::validate::{Bound, finite};
use crate::model::Side;
use crate::stability::friction::{FrictionVerdict, friction_check};
use crate::stability::ft_zmp::{
    DEFAULT_CONTACT_THRESHOLD, FootLoad, FootReading, FtSensors, FtZmpError, Wrench, zmp_series,
};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// One foot's reading: the ground reaction on the foot, in sensor axes,
/// its moment about the sensor origin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct WrenchIn {
    /// Force (N), sensor axes.
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub force_n: [f64; 3],
    /// Moment about the sensor origin (N·m), sensor axes.
    #[cfg_attr(feature = "openapi", schema(min_items = 3, max_items = 3))]
    pub torque_nm: [f64; 3],
}

/// Both feet at one sample; a foot left out reads nothing (unloaded).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ReadingIn {
    /// Left foot sensor.
    #[serde(default)]
    pub left: Option<WrenchIn>,
    /// Right foot sensor.
    #[serde(default)]
    pub right: Option<WrenchIn>,
}

/// Where the sensors sit and where the soles are.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct FtSetup {
    /// Left sensor pose in the left sole frame (default: at the sole origin, sole axes).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = Origin::default))]
    pub left_sensor: Origin,
    /// Right sensor pose in the right sole frame.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = Origin::default))]
    pub right_sensor: Origin,
    /// Left sole pose in the world (default: the world origin).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = Origin::default))]
    pub left_sole: Origin,
    /// Right sole pose in the world.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(default = Origin::default))]
    pub right_sole: Origin,
    /// Least normal force of a loaded foot (N), default 1.
    #[serde(default = "default_threshold")]
    #[cfg_attr(feature = "openapi", schema(default = default_threshold))]
    pub threshold_n: f64,
    /// Friction coefficient for the friction-cone check, in (0, 10] (none
    /// if omitted; Virgala et al. 2022 uses 0.8, rubber on dry concrete).
    #[serde(default)]
    pub mu: Option<f64>,
    /// Sample period (s), in (0, 1], default 0.005.
    #[serde(default = "super::gait::default_dt")]
    #[cfg_attr(feature = "openapi", schema(default = super::gait::default_dt, exclusive_minimum = 0.0, maximum = 1.0))]
    pub dt_s: f64,
}

fn default_threshold() -> f64 {
    DEFAULT_CONTACT_THRESHOLD
}

/// F/T readings as JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[cfg_attr(feature = "openapi", schema(example = json!({
    "setup": {
        "left_sensor": {"xyz_m": [0.0, 0.0, 0.05]},
        "right_sensor": {"xyz_m": [0.0, 0.0, 0.05]},
        "left_sole": {"xyz_m": [0.0, 0.12, 0.0]},
        "right_sole": {"xyz_m": [0.0, -0.12, 0.0]},
        "mu": 0.8
    },
    "readings": [
        {"left": {"force_n": [2.0, 0.0, 150.0], "torque_nm": [0.5, -3.0, 0.1]}, "right": {"force_n": [-2.0, 0.0, 160.0], "torque_nm": [-0.4, -2.5, 0.0]}},
        {"left": {"force_n": [5.0, 1.0, 300.0], "torque_nm": [1.0, -6.0, 0.2]}}
    ]
})))]
#[serde(deny_unknown_fields)]
pub struct FtZmpRequest {
    /// Sensors, soles and options.
    #[serde(default)]
    pub setup: Option<FtSetup>,
    /// One entry per sample, at most 200,000.
    #[cfg_attr(feature = "openapi", schema(min_items = 1, max_items = 200000))]
    pub readings: Vec<ReadingIn>,
}

/// Which feet are loaded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum LoadedFeet {
    /// Neither (no ZMP).
    None,
    /// The left foot.
    Left,
    /// The right foot.
    Right,
    /// Both.
    Both,
}

/// The friction check of one foot over the series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FrictionOut {
    /// Margin μ·f_n − |f_t| per sample (N); `null` when the foot is not in contact.
    pub margin_n: Vec<Option<f64>>,
    /// |f_t| / (μ f_n) per sample; `null` when not in contact.
    pub utilisation: Vec<Option<f64>>,
    /// Samples at which the foot would slip.
    pub samples_slipping: usize,
    /// Smallest margin (N), if the foot is ever in contact.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub worst_margin_n: Option<f64>,
}

/// CoPs, ZMP and friction per sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FtZmpResponse {
    /// Number of samples.
    pub samples: usize,
    /// Sample times (s).
    pub t_s: Vec<f64>,
    /// Left CoP (m, world); `null` when unloaded.
    pub left_cop_m: Vec<Option<[f64; 3]>>,
    /// Right CoP (m, world).
    pub right_cop_m: Vec<Option<[f64; 3]>>,
    /// Left normal force (N).
    pub left_normal_force_n: Vec<f64>,
    /// Right normal force (N).
    pub right_normal_force_n: Vec<f64>,
    /// Combined ZMP (m, world x–y); `null` with no foot loaded.
    pub zmp_m: Vec<Option<[f64; 2]>>,
    /// Which feet are loaded.
    pub loaded: Vec<LoadedFeet>,
    /// With μ: the friction check of each foot.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<[FrictionOut; 2]>,
}

fn iso(o: &Origin, at: &str) -> Result<Isometry3<f64>, Problem> {
    finite_origin(o, at)
}

fn ft_problem(e: FtZmpError, at: &str) -> Problem {
    Problem::invalid(at, e.to_string())
}

/// Numbers per sample of an F/T ZMP reply: t, both CoPs and normal forces,
/// the ZMP and the loaded feet; with `mu`, each foot's friction margin and
/// utilisation besides.
fn ft_fields_per_sample(mu: bool) -> usize {
    12 + if mu { 4 } else { 0 }
}

/// Checks the reply of `n` samples against the output cap.
fn check_ft_output(ctx: &Ctx, n: usize, mu: bool, at: &str) -> Result<(), Problem> {
    let per = ft_fields_per_sample(mu);
    admit_output(
        ctx,
        output_values(n, per, 0),
        n,
        Work::Series,
        at,
        &format!("{n} samples × {per} numbers: give at most {} samples", MAX_OUTPUT_VALUES / per),
    )
}

/// Computes CoPs and the ZMP from JSON readings.
pub fn ft_zmp(req: FtZmpRequest, ctx: &Ctx) -> Result<FtZmpResponse, Problem> {
    let setup = req.setup.unwrap_or(FtSetup {
        left_sensor: Origin::default(),
        right_sensor: Origin::default(),
        left_sole: Origin::default(),
        right_sole: Origin::default(),
        threshold_n: DEFAULT_CONTACT_THRESHOLD,
        mu: None,
        dt_s: 0.005,
    });
    let n = req.readings.len();
    if n == 0 || n > MAX_FT_SAMPLES {
        return Err(Problem::invalid("/readings", format!("{n} samples; give 1 to {MAX_FT_SAMPLES}")));
    }
    check_ft_output(ctx, n, setup.mu.is_some(), "/readings")?;
    let soles = [iso(&setup.left_sole, "/setup/left_sole")?, iso(&setup.right_sole, "/setup/right_sole")?];
    let mut readings = Vec::with_capacity(n);
    for (k, r) in req.readings.iter().enumerate() {
        ctx.cancel.check()?;
        let mut pair = [
            FootReading { sole_in_world: soles[0], wrench: zero() },
            FootReading { sole_in_world: soles[1], wrench: zero() },
        ];
        for (i, (side, w)) in [("left", r.left), ("right", r.right)].into_iter().enumerate() {
            if let Some(w) = w {
                for (field, v) in [("force_n", w.force_n), ("torque_nm", w.torque_nm)] {
                    finite(&format!("/readings/{k}/{side}/{field}"), &v)?;
                }
                pair[i].wrench = Wrench { force: Vector3::from(w.force_n), torque: Vector3::from(w.torque_nm) };
            }
        }
        readings.push(pair);
    }
    compute(&setup, &readings, "/setup", ctx.cancel)
}

fn zero() -> Wrench {
    Wrench { force: Vector3::zeros(), torque: Vector3::zeros() }
}

/// The common computation for JSON and CSV input.
///
/// Polls `cancel` between the stages and per sample of the friction check;
/// the ZMP series itself (about 100 ns a sample, 20 ms at the cap) is not
/// interrupted.
fn compute(
    setup: &FtSetup,
    readings: &[[FootReading; 2]],
    at: &str,
    cancel: &Cancel,
) -> Result<FtZmpResponse, Problem> {
    Bound::positive("N").check(&format!("{at}/threshold_n"), setup.threshold_n)?;
    super::limits::SAMPLE_PERIOD.check(&format!("{at}/dt_s"), setup.dt_s)?;
    super::limits::FRICTION.check_opt(&format!("{at}/mu"), setup.mu)?;
    let sensors = FtSensors {
        sensor_in_sole: [
            iso(&setup.left_sensor, &format!("{at}/left_sensor"))?,
            iso(&setup.right_sensor, &format!("{at}/right_sensor"))?,
        ],
        threshold: setup.threshold_n,
    };
    cancel.check()?;
    let series = zmp_series(&sensors, readings).map_err(|e| ft_problem(e, at))?;
    cancel.check()?;
    let n = series.len();
    let cop = |l: &FootLoad| l.cop().map(|c| [c.point.x, c.point.y, c.point.z]);
    let normal = |l: &FootLoad| match l {
        FootLoad::Loaded(c) => c.normal_force,
        FootLoad::Unloaded { normal_force } => *normal_force,
    };
    let friction = setup.mu.map(|mu| {
        [Side::Left, Side::Right].map(|side| -> Result<FrictionOut, Cancelled> {
            let i = if side == Side::Left { 0 } else { 1 };
            let mut out = FrictionOut {
                margin_n: Vec::with_capacity(n),
                utilisation: Vec::with_capacity(n),
                samples_slipping: 0,
                worst_margin_n: None,
            };
            for s in &series {
                cancel.check()?;
                let check = s.feet[i].cop().and_then(|c| friction_check(&c.force, &c.normal, mu).ok());
                match check {
                    Some(c) if c.verdict != FrictionVerdict::NoContact => {
                        if c.verdict == FrictionVerdict::Slips {
                            out.samples_slipping += 1;
                        }
                        out.worst_margin_n = Some(out.worst_margin_n.map_or(c.margin, |w: f64| w.min(c.margin)));
                        out.margin_n.push(Some(c.margin));
                        out.utilisation.push(c.utilisation);
                    }
                    _ => {
                        out.margin_n.push(None);
                        out.utilisation.push(None);
                    }
                }
            }
            Ok(out)
        })
    });
    let friction = match friction {
        Some([left, right]) => Some([left?, right?]),
        None => None,
    };
    Ok(FtZmpResponse {
        samples: n,
        t_s: (0..n).map(|k| k as f64 * setup.dt_s).collect(),
        left_cop_m: series.iter().map(|s| cop(&s.feet[0])).collect(),
        right_cop_m: series.iter().map(|s| cop(&s.feet[1])).collect(),
        left_normal_force_n: series.iter().map(|s| normal(&s.feet[0])).collect(),
        right_normal_force_n: series.iter().map(|s| normal(&s.feet[1])).collect(),
        zmp_m: series.iter().map(|s| s.zmp.map(|z| [z.point.x, z.point.y])).collect(),
        loaded: series
            .iter()
            .map(|s| match (s.feet[0].cop().is_some(), s.feet[1].cop().is_some()) {
                (false, false) => LoadedFeet::None,
                (true, false) => LoadedFeet::Left,
                (false, true) => LoadedFeet::Right,
                (true, true) => LoadedFeet::Both,
            })
            .collect(),
        friction,
    })
}

/// Query parameters of the CSV form: where the sensors and the soles are.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::IntoParams))]
#[cfg_attr(feature = "openapi", into_params(parameter_in = Query))]
#[serde(deny_unknown_fields)]
pub struct FtCsvQuery {
    /// Both sensors' height above their sole (m), axes parallel to the sole; default 0.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", param(default = 0.0))]
    pub sensor_height_m: f64,
    /// Left sole x, y (m) and yaw (rad) in the world (when the CSV has no pose columns); default 0.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", param(default = 0.0))]
    pub left_x_m: f64,
    /// Left sole y (m).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", param(default = 0.0))]
    pub left_y_m: f64,
    /// Left sole yaw (rad).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", param(default = 0.0))]
    pub left_yaw_rad: f64,
    /// Right sole x (m).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", param(default = 0.0))]
    pub right_x_m: f64,
    /// Right sole y (m).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", param(default = 0.0))]
    pub right_y_m: f64,
    /// Right sole yaw (rad).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", param(default = 0.0))]
    pub right_yaw_rad: f64,
    /// Friction coefficient for the friction check, in (0, 10].
    #[serde(default)]
    pub mu: Option<f64>,
    /// Least normal force of a loaded foot (N), default 1.
    #[serde(default = "default_threshold")]
    #[cfg_attr(feature = "openapi", param(default = default_threshold))]
    pub threshold_n: f64,
    /// Sample period (s), in (0, 1], when the CSV has no `t_s` column; default 0.005.
    #[serde(default = "super::gait::default_dt")]
    #[cfg_attr(feature = "openapi", param(default = super::gait::default_dt))]
    pub dt_s: f64,
}

impl Default for FtCsvQuery {
    /// No query string: every default.
    fn default() -> FtCsvQuery {
        FtCsvQuery {
            sensor_height_m: 0.0,
            left_x_m: 0.0,
            left_y_m: 0.0,
            left_yaw_rad: 0.0,
            right_x_m: 0.0,
            right_y_m: 0.0,
            right_yaw_rad: 0.0,
            mu: None,
            threshold_n: default_threshold(),
            dt_s: super::gait::default_dt(),
        }
    }
}

/// The CSV columns, per foot: force, moment, and optionally the sole pose.
const WRENCH_COLUMNS: [&str; 6] = ["fx_n", "fy_n", "fz_n", "mx_nm", "my_nm", "mz_nm"];
const POSE_COLUMNS: [&str; 3] = ["x_m", "y_m", "yaw_rad"];

/// Computes CoPs and the ZMP from CSV (RFC 4180, read by the `csv` crate:
/// quoted fields, a leading byte-order mark and CRLF line ends work): a
/// header line, then one row per sample. Columns (any order, names as
/// below, each once; unknown ones are an error): `t_s` (optional; its first
/// step sets dt), `left_fx_n … left_mz_nm` and `right_fx_n … right_mz_nm`
/// (a foot without its six columns is unloaded), and optionally `left_x_m,
/// left_y_m, left_yaw_rad` (and right) for sole poses that change per
/// sample. Blank lines and lines starting with `#` are skipped.
pub fn ft_zmp_csv(csv: &str, query: &FtCsvQuery, ctx: &Ctx) -> Result<FtZmpResponse, Problem> {
    // Errors name the line of the record's first byte (a record's
    // position is where its read began: before the blank lines it skipped).
    let csv_error = |at: Option<&csv::Position>, msg: String| {
        let start = at.map_or(0, |p| p.byte() as usize).min(csv.len());
        let skipped = csv.as_bytes()[start..].iter().take_while(|b| matches!(b, b'\r' | b'\n')).count();
        let line = 1 + csv.as_bytes()[..start + skipped].iter().filter(|&&b| b == b'\n').count();
        Problem::field(ProblemKind::InvalidRequest, "", format!("CSV line {line}: {msg}"))
    };
    let mut reader =
        csv::ReaderBuilder::new().has_headers(false).flexible(true).trim(csv::Trim::All).from_reader(csv.as_bytes());
    // Comment lines are records whose first field starts with `#` (the
    // crate's own comment option loses count of the lines they take).
    let comment = |r: &csv::StringRecord| r.get(0).is_some_and(|f| f.starts_with('#'));
    let mut rows = reader
        .records()
        .filter(|r| !r.as_ref().is_ok_and(comment))
        .map(|r| r.map_err(|e| csv_error(e.position(), format!("not CSV: {e}"))));
    let Some(header) = rows.next().transpose()? else {
        return Err(csv_error(None, "the CSV is empty; it needs a header line of column names".into()));
    };
    let header_line = header.position();
    let names: Vec<&str> = header.iter().collect();
    let known = |name: &str| {
        name == "t_s"
            || ["left_", "right_"].iter().any(|p| {
                name.strip_prefix(p).is_some_and(|rest| WRENCH_COLUMNS.contains(&rest) || POSE_COLUMNS.contains(&rest))
            })
    };
    if let Some((i, twice)) = names.iter().enumerate().find(|(i, n)| names[..*i].contains(n)) {
        let first = names.iter().position(|n| n == twice).unwrap_or(i) + 1;
        return Err(csv_error(
            header_line,
            format!("column '{twice}' appears twice (columns {first} and {}); give each column once", i + 1),
        ));
    }
    if let Some(bad) = names.iter().find(|n| !known(n)) {
        return Err(csv_error(
            header_line,
            format!(
                "unknown column '{bad}'; columns are t_s, left_/right_ + fx_n fy_n fz_n mx_nm my_nm mz_nm, and optionally x_m y_m yaw_rad"
            ),
        ));
    }
    let col = |name: String| names.iter().position(|n| *n == name);
    let wrench_cols = |side: &str| -> Result<Option<[usize; 6]>, Problem> {
        let found: Vec<Option<usize>> = WRENCH_COLUMNS.iter().map(|c| col(format!("{side}_{c}"))).collect();
        match found.iter().filter(|f| f.is_some()).count() {
            0 => Ok(None),
            6 => Ok(Some([0, 1, 2, 3, 4, 5].map(|i| found[i].unwrap_or(0)))),
            _ => Err(csv_error(
                header_line,
                format!("the {side} foot needs all six columns {side}_fx_n … {side}_mz_nm, or none"),
            )),
        }
    };
    let wrenches = [wrench_cols("left")?, wrench_cols("right")?];
    let poses = ["left", "right"].map(|side| POSE_COLUMNS.map(|c| col(format!("{side}_{c}"))));
    let t_col = col("t_s".into());
    let height = query.sensor_height_m;
    let setup = FtSetup {
        left_sensor: Origin { xyz_m: [0.0, 0.0, height], rpy_rad: [0.0; 3] },
        right_sensor: Origin { xyz_m: [0.0, 0.0, height], rpy_rad: [0.0; 3] },
        left_sole: Origin { xyz_m: [query.left_x_m, query.left_y_m, 0.0], rpy_rad: [0.0, 0.0, query.left_yaw_rad] },
        right_sole: Origin { xyz_m: [query.right_x_m, query.right_y_m, 0.0], rpy_rad: [0.0, 0.0, query.right_yaw_rad] },
        threshold_n: query.threshold_n,
        mu: query.mu,
        dt_s: query.dt_s,
    };
    let soles = [iso(&setup.left_sole, "/left_x_m")?, iso(&setup.right_sole, "/right_x_m")?];
    let mut readings = Vec::new();
    let mut times = Vec::new();
    for row in rows {
        ctx.cancel.check()?;
        let cells = row?;
        let line = cells.position();
        if cells.len() != names.len() {
            return Err(csv_error(line, format!("{} values for {} columns", cells.len(), names.len())));
        }
        let value = |c: usize| -> Result<f64, Problem> {
            let cell = &cells[c];
            cell.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| csv_error(line, format!("column {}: '{cell}' is not a finite number", names[c])))
        };
        if readings.len() == MAX_FT_SAMPLES {
            return Err(csv_error(line, format!("more than {MAX_FT_SAMPLES} samples")));
        }
        let mut pair = [
            FootReading { sole_in_world: soles[0], wrench: zero() },
            FootReading { sole_in_world: soles[1], wrench: zero() },
        ];
        for f in 0..2 {
            if let Some(cols) = wrenches[f] {
                let v = cols.map(&value);
                let mut w = [0.0; 6];
                for (k, x) in v.into_iter().enumerate() {
                    w[k] = x?;
                }
                pair[f].wrench =
                    Wrench { force: Vector3::new(w[0], w[1], w[2]), torque: Vector3::new(w[3], w[4], w[5]) };
            }
            if poses[f].iter().any(Option::is_some) {
                let get = |j: usize| poses[f][j].map_or(Ok(0.0), &value);
                let (x, y, yaw) = (get(0)?, get(1)?, get(2)?);
                pair[f].sole_in_world = Isometry3::from_parts(
                    Translation3::new(x, y, 0.0),
                    UnitQuaternion::from_euler_angles(0.0, 0.0, yaw),
                );
            }
        }
        if let Some(c) = t_col {
            times.push(value(c)?);
        }
        readings.push(pair);
    }
    if readings.is_empty() {
        return Err(csv_error(header_line, "no data rows after the header".into()));
    }
    let mut setup = setup;
    if times.len() >= 2 {
        let dt = times[1] - times[0];
        if dt <= 0.0 || times.windows(2).any(|w| w[1] <= w[0]) {
            return Err(csv_error(header_line, "t_s must increase from row to row".into()));
        }
        setup.dt_s = dt;
    }
    check_ft_output(ctx, readings.len(), setup.mu.is_some(), "")?;
    let mut out = compute(&setup, &readings, "", ctx.cancel)?;
    if !times.is_empty() {
        out.t_s = times;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const PLAIN: &str = "t_s,left_fx_n,left_fy_n,left_fz_n,left_mx_nm,left_my_nm,left_mz_nm\n\
                         0,0,0,100,0,-2,0\n\
                         0.01,0,0,100,1,-4,0\n";

    fn zmp(csv: &str) -> Result<FtZmpResponse, Problem> {
        ft_zmp_csv(csv, &FtCsvQuery::default(), &Ctx::detached())
    }

    /// What spreadsheets write: a UTF-8 byte-order mark, quoted column
    /// names, CRLF line ends, a blank line and a comment. Same numbers
    /// as the plain file, to the bit: only the parsing differs.
    #[test]
    fn a_spreadsheets_csv_reads_as_the_plain_one() {
        let plain = zmp(PLAIN).unwrap();
        // CoP x = -my / fz: 2 cm and 4 cm ahead of the sensor; y = mx / fz.
        assert_eq!(plain.zmp_m[1].unwrap()[0], 0.04);
        assert_eq!(plain.zmp_m[1].unwrap()[1], 0.01);
        let excel = "\u{feff}\"t_s\",\"left_fx_n\",\"left_fy_n\",\"left_fz_n\",\"left_mx_nm\",\"left_my_nm\",\"left_mz_nm\"\r\n\
                     # exported\r\n\
                     0,0,0,100,0,-2,0\r\n\r\n\
                     \"0.01\",0,0,100,1,-4,0\r\n";
        assert_eq!(serde_json::to_value(zmp(excel).unwrap()).unwrap(), serde_json::to_value(plain).unwrap());
    }

    /// A bad cell is named by its column and its line, counting the lines
    /// a comment or a blank takes.
    #[test]
    fn errors_name_the_line_and_the_column() {
        let bad = PLAIN.replace("0.01,0,0,100", "# a comment\n\n0.01,0,0,x100");
        let p = zmp(&bad).unwrap_err();
        assert!(p.detail.starts_with("CSV line 5: column left_fz_n: 'x100' is not a finite number"), "{}", p.detail);
        let p = zmp("t_s,left_fz_n\n").unwrap_err();
        assert!(p.detail.starts_with("CSV line 1: the left foot needs all six columns"), "{}", p.detail);
        let p = zmp("t_s,left_fz\n0,1\n").unwrap_err();
        assert!(p.detail.starts_with("CSV line 1: unknown column 'left_fz'"), "{}", p.detail);
        let p = zmp("\u{feff}\"t_s\",t_s\n0,0\n").unwrap_err();
        assert!(p.detail.starts_with("CSV line 1: column 't_s' appears twice (columns 1 and 2)"), "{}", p.detail);
        let p = zmp("").unwrap_err();
        assert!(p.detail.contains("the CSV is empty"), "{}", p.detail);
        let p = zmp(&PLAIN.replace("0,0,0,100,0,-2,0", "0,0,0,100,0,-2")).unwrap_err();
        assert!(p.detail.starts_with("CSV line 2: 6 values for 7 columns"), "{}", p.detail);
    }
}
