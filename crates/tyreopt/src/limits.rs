//! Input ranges and size limits, in one table (docs/RANGES.md lists the same rows with their
//! reasons; a test keeps the two in step).
//!
//! Every spec key with a physical range has one row in [`RANGES`]. The shared checks
//! [`crate::error::check_positive`], [`crate::error::check_non_negative`] and
//! [`crate::error::check_range`] look their field up here, so each value is checked once, at
//! validation, against both the check's own rule and the row's range.
//!
//! Size limits bound what a file may make the program do: [`MAX_INPUT_BYTES`] per input file,
//! [`MAX_ROAD_ROWS`] rows and [`MAX_ROAD_DISTANCE_M`] of road, speeds up to
//! [`MAX_ROAD_SPEED_KMH`], and [`MAX_RBF_SAMPLES`] RRC samples per fit.

/// Largest input file read \[bytes\] (64 MiB): the biggest shipped file is ~1 MB; reading stops
/// at this size, so `/dev/zero`-like inputs cannot exhaust memory.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;
/// Most rows of a road profile (1 000 000: a 2 000 km road at 2 m rows).
pub const MAX_ROAD_ROWS: usize = 1_000_000;
/// Longest road profile and largest distance value \[m\] (2 000 km: beyond two days of driving
/// in one mission; the driver's grid then has at most 4 million cells at its finest step).
pub const MAX_ROAD_DISTANCE_M: f64 = 2.0e6;
/// Longest stop in a road profile \[s\] (one day).
pub const MAX_STOP_S: f64 = 86_400.0;
/// Highest target speed in a road profile \[km/h\] (150 km/h: above every truck speed limit
/// and every truck's governed top speed, ~90 km/h in the EU).
pub const MAX_ROAD_SPEED_KMH: f64 = 150.0;
/// Lowest non-zero target speed in a road profile \[km/h\] (1 km/h: a walking-pace crawl; below
/// it a target speed is a stop, give 0). Near-zero speeds make fuel per distance absurd.
pub const MIN_MOVING_SPEED_KMH: f64 = 1.0;
/// Largest road curvature \[1/m\] (0.1: a 10 m radius, below a truck's ~12 m turning radius).
pub const MAX_CURVATURE_PER_M: f64 = 0.1;
/// Largest lateral acceleration at a row's target speed in its curve \[m/s²\] (4 m/s², ~0.4 g:
/// beyond it a loaded truck rolls over or slides; the target speed is not drivable).
pub const MAX_ROAD_LATERAL_ACCEL_M_S2: f64 = 4.0;
/// Most RRC samples one RBF fit takes (6 000). The dense fit holds ~16·n² bytes and `rrc fit`'s
/// leave-one-out check inverts the dense (n+7)² system: measured at 8 000 samples, `rrc fit` took
/// 92 s and peaked at 2.5 GB; at 6 000 it takes 29 s (the fit itself 5 s) and 1.46 GB, under
/// 2 GB, with held-out RMS error 0.12 %. More samples need a
/// partition-of-unity or compactly supported fit.
pub const MAX_RBF_SAMPLES: usize = 6_000;
/// Most samples `rrc generate --n` writes (as many as one fit takes).
pub const MAX_GENERATE_SAMPLES: usize = MAX_RBF_SAMPLES;
/// Longest message shown to the user \[chars\].
pub const MAX_MESSAGE_CHARS: usize = 300;
/// Longest token of a file quoted in a message \[chars\].
pub const MAX_TOKEN_CHARS: usize = 24;

/// One row of the range table: a key (as the validation code names it), its closed range, the
/// unit and the physical reason.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Field name as checked, e.g. `truck.curb_mass_kg`; `[]` stands for any list index.
    pub key: &'static str,
    /// Smallest value allowed.
    pub lo: f64,
    /// Largest value allowed.
    pub hi: f64,
    /// Unit of the value.
    pub unit: &'static str,
    /// Why the bounds are where they are.
    pub reason: &'static str,
}

const fn r(key: &'static str, lo: f64, hi: f64, unit: &'static str, reason: &'static str) -> Range {
    Range {
        key,
        lo,
        hi,
        unit,
        reason,
    }
}

/// The range of every spec key that has one (see docs/RANGES.md).
pub const RANGES: &[Range] = &[
    // truck
    r(
        "truck.curb_mass_kg",
        500.0,
        60_000.0,
        "kg",
        "a light rigid to a heavy tractor",
    ),
    r(
        "truck.wheelbase_m",
        1.5,
        12.0,
        "m",
        "short tractors to long rigid chassis",
    ),
    r(
        "truck.curb_cog_height_m",
        0.2,
        4.0,
        "m",
        "above ground, below the cab roof",
    ),
    r(
        "truck.platform_start_x_m",
        0.0,
        20.0,
        "m",
        "behind the front axle, within a truck's length",
    ),
    r(
        "truck.payload_capacity_kg",
        1.0,
        100_000.0,
        "kg",
        "the payload range of mission.payload_kg",
    ),
    r(
        "truck.payload_cog_height_m",
        0.2,
        5.0,
        "m",
        "a loaded body's height",
    ),
    r(
        "truck.cd_a_m2",
        0.5,
        20.0,
        "m²",
        "drag area of vans to tall trucks (VECTO: 4-8 m²)",
    ),
    r(
        "truck.aux_power_kw",
        0.0,
        100.0,
        "kW",
        "auxiliaries incl. a refrigeration unit",
    ),
    r(
        "truck.powertrain.gear_ratios[]",
        0.3,
        30.0,
        "-",
        "overdrive to crawler gears",
    ),
    r(
        "truck.powertrain.final_drive_ratio",
        1.0,
        15.0,
        "-",
        "truck axle ratios are 2-7",
    ),
    r(
        "truck.powertrain.shift.upshift_reference_rpm",
        400.0,
        5000.0,
        "rpm",
        "diesel speed range",
    ),
    r(
        "truck.powertrain.shift.downshift_reference_rpm",
        400.0,
        5000.0,
        "rpm",
        "diesel speed range",
    ),
    r(
        "truck.engine.idle_speed_rpm",
        300.0,
        1500.0,
        "rpm",
        "diesel idle speeds are 500-800 rpm",
    ),
    r(
        "truck.engine.displacement_l",
        0.5,
        30.0,
        "l",
        "truck diesels are 4-16 l",
    ),
    r(
        "truck.ride.cab_seat.seat_mass_kg",
        10.0,
        300.0,
        "kg",
        "seat with driver",
    ),
    r(
        "truck.ride.cab_seat.seat_k_n_per_m",
        1.0e3,
        1.0e6,
        "N/m",
        "suspended to rigid seats",
    ),
    r(
        "truck.ride.cab_seat.seat_c_ns_per_m",
        0.0,
        1.0e5,
        "N·s/m",
        "undamped to overdamped seat",
    ),
    r(
        "truck.ride.cab_seat.cab_mass_kg",
        100.0,
        5_000.0,
        "kg",
        "sleeper cabs are ~1 t",
    ),
    r(
        "truck.ride.cab_seat.cab_mount_k_n_per_m",
        1.0e4,
        1.0e7,
        "N/m",
        "air to rubber mounts",
    ),
    r(
        "truck.ride.cab_seat.cab_mount_c_ns_per_m",
        0.0,
        1.0e6,
        "N·s/m",
        "cab damper range",
    ),
    r(
        "truck.ride.front_axle_mass_kg",
        100.0,
        3_000.0,
        "kg",
        "unsprung mass of a steer axle",
    ),
    r(
        "truck.ride.front_suspension_k_n_per_m",
        1.0e4,
        1.0e7,
        "N/m",
        "air to steel leaf springs",
    ),
    r(
        "truck.ride.front_suspension_c_ns_per_m",
        0.0,
        1.0e6,
        "N·s/m",
        "axle damper range",
    ),
    r(
        "truck.ride.rear_axle_mass_kg",
        100.0,
        5_000.0,
        "kg",
        "unsprung mass of a drive axle",
    ),
    r(
        "truck.ride.rear_suspension_k_n_per_m",
        1.0e4,
        1.0e7,
        "N/m",
        "air to steel leaf springs",
    ),
    r(
        "truck.ride.rear_suspension_c_ns_per_m",
        0.0,
        1.0e6,
        "N·s/m",
        "axle damper range",
    ),
    // mission
    r(
        "mission.air_density_kg_m3",
        0.5,
        1.6,
        "kg/m³",
        "5 000 m altitude to -50 °C at sea level",
    ),
    r(
        "mission.requirements.comfort_limit_m_s2",
        0.05,
        10.0,
        "m/s²",
        "ISO 2631 comfort scale",
    ),
    // economics (fields relative to `economics`)
    r(
        "fuel_price_per_l",
        0.0,
        1.0e5,
        "currency/l",
        "any currency's diesel price",
    ),
    r("co2_kg_per_l", 0.0, 5.0, "kg/l", "diesel is 2.6 kg/l"),
    // tyre (fields relative to the tyre)
    r(
        "min_tread_depth_mm",
        0.0,
        40.0,
        "mm",
        "the tread_depth_mm range",
    ),
    r("price", 0.0, 1.0e7, "currency", "any currency's tyre price"),
    r(
        "fz_iso_n",
        5_000.0,
        100_000.0,
        "N",
        "ISO 28580 test loads of truck tyres",
    ),
    r(
        "wheel_inertia_kg_m2",
        0.0,
        200.0,
        "kg·m²",
        "the truck.wheel_inertia_kg_m2 range",
    ),
    r(
        "wear_constant_k_nm_per_j",
        0.0,
        1.0,
        "N·m/J",
        "default 0.007; 100x that wears out in km",
    ),
    r(
        "temperature_coefficient_per_k",
        0.0,
        1.0,
        "1/K",
        "default 0.01",
    ),
    r(
        "pattern_coefficient_per_mm",
        0.0,
        1.0,
        "1/mm",
        "default 0.01",
    ),
    r(
        "deflection_alpha1_m_psi_per_n",
        0.0,
        1.0,
        "m·psi/N",
        "default 8.7e-5; wide enough for the model's mm-reading test (1e3×)",
    ),
    r(
        "deflection_alpha2_m2_per_n",
        0.0,
        1.0,
        "m²/N",
        "default 1e-8; wide enough for the model's mm-reading test (1e6×)",
    ),
    r(
        "heat_transfer_beta_w_per_m2_k",
        0.1,
        1_000.0,
        "W/(m²·K)",
        "free to forced convection",
    ),
    r("cornering.p1_per_rad", 0.1, 100.0, "1/rad", "default 8.6"),
    r("cornering.p2", 0.1, 100.0, "-", "default 2.46"),
    r(
        "cornering.fz0_n",
        1_000.0,
        100_000.0,
        "N",
        "truck tyre nominal loads",
    ),
    r(
        "cornering.pressure_ref_kpa",
        100.0,
        1_500.0,
        "kPa",
        "the pressure_kpa range",
    ),
    r(
        "cornering.width_ref_mm",
        150.0,
        700.0,
        "mm",
        "the width_mm range",
    ),
    r(
        "friction.mu0_dry",
        0.1,
        2.0,
        "-",
        "peak friction of rubber on roads is 0.3-1.2",
    ),
    r(
        "friction.mu0_wet",
        0.05,
        2.0,
        "-",
        "wet peak friction is 0.2-0.8",
    ),
    r("friction.load_sensitivity", 0.0, 1.0, "-", "default 0.15"),
    r(
        "friction.fz0_n",
        1_000.0,
        100_000.0,
        "N",
        "truck tyre nominal loads",
    ),
    r(
        "friction.wet_groove_ref_mm",
        0.5,
        40.0,
        "mm",
        "the groove_depth_mm range",
    ),
];

/// The row of `field` (an index `[n]` in the name matches `[]`), if it has one.
pub fn range_of(field: &str) -> Option<&'static Range> {
    let bytes = field.as_bytes();
    // Fast reject: every key starts with a lowercase letter and is short.
    if bytes.len() > 64 {
        return None;
    }
    // The table as a hash map, built once (the shared checks call this on every validation),
    // with a word-at-a-time hash: the keys are short, fixed and not attacker-chosen.
    type Index = std::collections::HashMap<
        &'static str,
        &'static Range,
        std::hash::BuildHasherDefault<KeyHasher>,
    >;
    static INDEX: std::sync::OnceLock<(Index, KeyFilter)> = std::sync::OnceLock::new();
    let (index, filter) = INDEX.get_or_init(|| {
        let index: Index = RANGES.iter().map(|r| (r.key, r)).collect();
        let mut filter = KeyFilter::default();
        for r in RANGES {
            filter.insert(r.key);
        }
        (index, filter)
    });
    if !bytes.contains(&b'[') {
        // most checked fields (the physics functions' arguments) have no row: a filter
        // answers those without probing the map
        if !filter.may_contain(field) {
            return None;
        }
        return index.get(field).copied();
    }
    let key = match (field.find('['), field.rfind(']')) {
        (Some(a), Some(b)) if a < b => format!("{}[]{}", &field[..a], &field[b + 1..]),
        _ => field.to_string(),
    };
    index.get(key.as_str()).copied()
}

/// A 1024-bit filter of the table's keys (one bit per key, from [`KeyHasher`]): a clear bit
/// means the key is certainly not in the table; a set bit means look it up.
#[derive(Default)]
struct KeyFilter([u64; 16]);

impl KeyFilter {
    fn bit(key: &str) -> (usize, u64) {
        use std::hash::Hasher;
        let mut h = KeyHasher::default();
        h.write(key.as_bytes());
        let b = (h.finish() >> 54) as usize; // the top 10 bits
        (b >> 6, 1u64 << (b & 63))
    }

    fn insert(&mut self, key: &str) {
        let (w, m) = Self::bit(key);
        self.0[w] |= m;
    }

    #[inline]
    fn may_contain(&self, key: &str) -> bool {
        let (w, m) = Self::bit(key);
        self.0[w] & m != 0
    }
}

/// A multiply–rotate hash over 8-byte words (the FxHash construction): a few instructions per
/// word where SipHash takes dozens, for [`range_of`]'s fixed table of short keys.
#[derive(Default, Clone, Copy)]
struct KeyHasher(u64);

impl KeyHasher {
    const K: u64 = 0x51_7c_c1_b7_27_22_0a_95;

    #[inline]
    fn add(&mut self, word: u64) {
        self.0 = (self.0.rotate_left(5) ^ word).wrapping_mul(Self::K);
    }
}

impl std::hash::Hasher for KeyHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            let mut w = [0u8; 8];
            w.copy_from_slice(c);
            self.add(u64::from_le_bytes(w));
        }
        let rest = chunks.remainder();
        if !rest.is_empty() {
            let mut w = [0u8; 8];
            w[..rest.len()].copy_from_slice(rest);
            self.add(u64::from_le_bytes(w) ^ ((rest.len() as u64) << 59));
        }
    }

    #[inline]
    fn write_u8(&mut self, i: u8) {
        self.add(u64::from(i));
    }

    #[inline]
    fn finish(&self) -> u64 {
        self.0
    }
}

/// Report keys that may be `null` in JSON, with the reason (the schema's optional numbers).
pub const OPTIONAL_REPORT_KEYS: &[(&str, &str)] = &[
    (
        "per_tonne_km",
        "cost per tonne-km is undefined at zero payload",
    ),
    ("annual_km", "the mission gives no distance per year"),
    ("per_year", "costs per year need the mission's annual_km"),
    (
        "size",
        "a design given by its dimensions has no size designation",
    ),
    (
        "load_index",
        "a design has no load index (the volume law rates it)",
    ),
    (
        "speed_symbol",
        "the tyre names no speed symbol and its size has no default",
    ),
    (
        "speed_kmh",
        "no speed symbol known, so no speed-rating check",
    ),
    ("declared_rrc_kg_per_t", "the tyre has no label RRC"),
    ("rrc_class", "the tyre has no label class"),
    (
        "rrc_band_kg_per_t",
        "the label RRC is a measured value, not a class's band",
    ),
];

/// A number in short form: at most 6 significant digits, exponent notation outside
/// 1e-4 ≤ |x| < 1e7 (`1e300`, `0.123457`, `12000`).
pub fn short(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-4..1e7).contains(&a) {
        let digits = 5 - a.log10().floor() as i32;
        let s = format!("{:.*}", digits.max(0) as usize, x);
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{x:.5e}");
        match s.split_once('e') {
            Some((m, e)) => {
                let m = if m.contains('.') {
                    m.trim_end_matches('0').trim_end_matches('.')
                } else {
                    m
                };
                format!("{m}e{e}")
            }
            None => s,
        }
    }
}

/// A short quoted token of file content for messages: at most [`MAX_TOKEN_CHARS`] characters,
/// control characters replaced, `…` when cut.
pub fn token(bytes: &[u8]) -> String {
    let text = String::from_utf8_lossy(&bytes[..bytes.len().min(4 * MAX_TOKEN_CHARS)]);
    let mut out: String = text
        .chars()
        .take(MAX_TOKEN_CHARS)
        .map(|c| if c.is_control() { '?' } else { c })
        .collect();
    if text.chars().count() > MAX_TOKEN_CHARS || bytes.len() > 4 * MAX_TOKEN_CHARS {
        out.push('…');
    }
    out
}

/// Longest message text of a library error \[chars\] (leaves room for the file name and line
/// within [`MAX_MESSAGE_CHARS`]).
pub const MAX_ERROR_TEXT_CHARS: usize = 220;

/// An error message made short: one line, every number of more than 12 characters in short
/// form ([`short`]), cut to [`MAX_ERROR_TEXT_CHARS`].
pub fn tidy(msg: String) -> String {
    tidy_to(msg, MAX_ERROR_TEXT_CHARS)
}

/// [`tidy`] of a borrowed message (what every [`crate::Error`] displays).
pub fn tidy_str(msg: &str) -> String {
    tidy(msg.to_string())
}

/// [`tidy`] with a chosen length limit \[chars\].
fn tidy_to(msg: String, max_chars: usize) -> String {
    let needs_numbers = msg
        .as_bytes()
        .windows(13)
        .any(|w| w.iter().filter(|b| b.is_ascii_digit()).count() >= 12);
    let needs_cut =
        msg.chars().count() > MAX_ERROR_TEXT_CHARS || msg.chars().any(|c| c == '\n' || c == '\r');
    if !needs_numbers && !needs_cut {
        return msg;
    }
    let mut out = String::with_capacity(msg.len().min(4 * MAX_ERROR_TEXT_CHARS));
    let chars: Vec<char> = msg.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let starts_number = c.is_ascii_digit()
            && (i == 0 || !(chars[i - 1].is_alphanumeric() || chars[i - 1] == '.'));
        if starts_number {
            let mut j = i;
            while j < chars.len() && chars[j].is_ascii_digit() {
                j += 1;
            }
            if j < chars.len() && chars[j] == '.' {
                j += 1;
                while j < chars.len() && chars[j].is_ascii_digit() {
                    j += 1;
                }
            }
            if j < chars.len() && (chars[j] == 'e' || chars[j] == 'E') {
                let mut k = j + 1;
                if k < chars.len() && (chars[k] == '-' || chars[k] == '+') {
                    k += 1;
                }
                if k < chars.len() && chars[k].is_ascii_digit() {
                    while k < chars.len() && chars[k].is_ascii_digit() {
                        k += 1;
                    }
                    j = k;
                }
            }
            let text: String = chars[i..j].iter().collect();
            match text.parse::<f64>() {
                Ok(v) if text.len() > 12 => out.push_str(&short(v)),
                _ => out.push_str(&text),
            }
            i = j;
            continue;
        }
        out.push(if c.is_control() { ' ' } else { c });
        i += 1;
    }
    if out.chars().count() > max_chars {
        out = out.chars().take(max_chars - 1).collect();
        out.push('…');
    }
    out
}

/// A message for the user: one line of at most [`MAX_MESSAGE_CHARS`] characters, long numbers
/// in short form.
pub fn one_line(msg: &str) -> String {
    tidy_to(msg.to_string(), MAX_MESSAGE_CHARS)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::check_table;

    #[test]
    fn short_numbers() {
        assert_eq!(short(1e300), "1e300");
        assert_eq!(short(-2.5e-7), "-2.5e-7");
        assert_eq!(short(12000.0), "12000");
        assert_eq!(short(0.1234567), "0.123457");
        assert_eq!(short(123.456789), "123.457");
        assert_eq!(short(5.0), "5");
        assert_eq!(short(f64::NAN), "NaN");
        assert!(short(1.0 / 3.0e-200).len() <= 12);
    }

    #[test]
    fn tidy_shortens_long_numbers_only() {
        let long = format!("got {}, line 12, 0.5 and 1e300", -1e200);
        let t = tidy(long);
        assert_eq!(t, "got -1e200, line 12, 0.5 and 1e300");
        assert_eq!(tidy("plain 123456 text".into()), "plain 123456 text");
        assert_eq!(tidy("x 0.977517106549365 y".into()), "x 0.977517 y");
        assert!(tidy("z".repeat(1000)).chars().count() <= MAX_ERROR_TEXT_CHARS);
    }

    #[test]
    fn tokens_and_lines_are_short() {
        let big = vec![b'x'; 100_000];
        assert!(token(&big).chars().count() <= MAX_TOKEN_CHARS + 1);
        assert_eq!(token(b"abc"), "abc");
        let long = "y".repeat(1000) + "\nz";
        let l = one_line(&long);
        assert!(l.chars().count() <= MAX_MESSAGE_CHARS && !l.contains('\n'));
    }

    #[test]
    fn table_rows_are_well_formed_and_documented() {
        let doc = include_str!("../../../docs/RANGES.md");
        for r in RANGES {
            assert!(
                r.lo <= r.hi && r.lo.is_finite() && r.hi.is_finite(),
                "{}",
                r.key
            );
            assert!(
                doc.contains(&format!("`{}`", r.key)),
                "docs/RANGES.md lacks {}",
                r.key
            );
        }
        assert!(check_table("truck.powertrain.gear_ratios[3]", 1e3).is_err());
        assert!(check_table("truck.powertrain.gear_ratios[3]", 3.0).is_ok());
        assert!(check_table("not.a.key", 1e300).is_ok());
    }

    #[test]
    fn every_row_is_found_by_its_key_and_only_by_it() {
        // the filter and the hash must never hide a row
        for r in RANGES {
            let found = range_of(r.key).unwrap_or_else(|| panic!("{} not found", r.key));
            assert_eq!(found.key, r.key);
            // a key one character longer or shorter is another key
            assert!(range_of(&format!("{}x", r.key)).is_none_or(|x| x.key != r.key));
            assert!(range_of(&r.key[..r.key.len() - 1]).is_none_or(|x| x.key != r.key));
        }
        for miss in [
            "",
            "load_n",
            "ride.front.tyre_k_n_per_m",
            "tyre.pressure_kpa!",
        ] {
            assert!(range_of(miss).is_none(), "{miss}");
        }
    }
}
