//! Many reports as one compact bytes object (`pack_reports` / `unpack_reports`: what a Dask
//! task sends back, and how a list of reports pickles).
//!
//! A report's compact JSON text is about 6 kB, most of it key names and the digits of ~150
//! numbers. Here each report is its text with every number taken out (a *template*, the
//! numbers replaced by the byte 0x01, which JSON text never holds raw) plus the numbers as
//! 8-byte values. The reports of one study share a handful of templates (they differ only in
//! their strings and in which values are null), so a chunk holds each template once and about
//! 1.4 kB per report. The text is put back together with serde_json's own number formatting
//! (`CompactFormatter`), so it is byte for byte what `serde_json::to_string` writes.
//!
//! Layout (integers little-endian):
//! ```text
//! "tyreopt-reports-v2\n"
//! u32 T, then T times: u32 length, template bytes (UTF-8)
//! u32 N, then N times: u32 template index
//! u32 M (numbers in all), then M tag bytes (0 f64, 1 i64, 2 u64, 3 f32), then M u64 values
//! ```
//! Report i's numbers follow report i-1's; their count is its template's number of marks.

use serde::Serialize;
use serde_json::ser::{CompactFormatter, Formatter};
use std::collections::HashMap;
use std::io::{self, Write};

/// The first bytes of a packed chunk.
pub const HEADER: &[u8] = b"tyreopt-reports-v2\n";
/// Where a number stood in a template.
const MARK: u8 = 0x01;

/// A number of a report, as serde_json was given it.
#[derive(Clone, Copy, Debug)]
enum Num {
    F64(f64),
    I64(i64),
    U64(u64),
    F32(f32),
}

impl Num {
    fn tag(self) -> u8 {
        match self {
            Num::F64(_) => 0,
            Num::I64(_) => 1,
            Num::U64(_) => 2,
            Num::F32(_) => 3,
        }
    }

    fn bits(self) -> u64 {
        match self {
            Num::F64(x) => x.to_bits(),
            Num::I64(x) => x as u64,
            Num::U64(x) => x,
            Num::F32(x) => u64::from(x.to_bits()),
        }
    }

    fn from_parts(tag: u8, bits: u64) -> Option<Num> {
        Some(match tag {
            0 => Num::F64(f64::from_bits(bits)),
            1 => Num::I64(bits as i64),
            2 => Num::U64(bits),
            3 => Num::F32(f32::from_bits(u32::try_from(bits).ok()?)),
            _ => return None,
        })
    }

    /// The number's JSON text, exactly as serde_json's compact serializer writes it.
    fn write(self, out: &mut Vec<u8>) -> io::Result<()> {
        let mut f = CompactFormatter;
        match self {
            Num::F64(x) => f.write_f64(out, x),
            Num::I64(x) => f.write_i64(out, x),
            Num::U64(x) => f.write_u64(out, x),
            Num::F32(x) => f.write_f32(out, x),
        }
    }
}

/// serde_json's compact output with each number replaced by [`MARK`] and kept in `nums`.
struct Capture<'a> {
    nums: &'a mut Vec<Num>,
}

impl Capture<'_> {
    fn mark<W: ?Sized + Write>(&mut self, w: &mut W, n: Num) -> io::Result<()> {
        self.nums.push(n);
        w.write_all(&[MARK])
    }
}

/// `Formatter` methods that capture their number as `Num::$var` (widened to its 64 bits).
macro_rules! capture {
    ($($name:ident: $t:ty => $var:ident as $wide:ty),* $(,)?) => {
        $(fn $name<W: ?Sized + Write>(&mut self, w: &mut W, v: $t) -> io::Result<()> {
            self.mark(w, Num::$var(<$wide>::from(v)))
        })*
    };
}

impl Formatter for Capture<'_> {
    capture! {
        write_i8: i8 => I64 as i64,
        write_i16: i16 => I64 as i64,
        write_i32: i32 => I64 as i64,
        write_i64: i64 => I64 as i64,
        write_u8: u8 => U64 as u64,
        write_u16: u16 => U64 as u64,
        write_u32: u32 => U64 as u64,
        write_u64: u64 => U64 as u64,
        write_f32: f32 => F32 as f32,
        write_f64: f64 => F64 as f64,
    }
}

/// One report of a decoded chunk: its template and where its numbers start.
#[derive(Clone, Copy)]
struct Item {
    template: u32,
    first: u32,
}

/// A decoded chunk: the bytes as received (sent on unchanged when the same reports are
/// packed again) and an index into them.
pub struct Packed {
    raw: Vec<u8>,
    /// Each template's byte range in `raw` and its number of marks.
    templates: Vec<(usize, usize, u32)>,
    items: Vec<Item>,
    /// Where the numbers' tags and values start in `raw` (read when a text is made).
    tags_at: usize,
    vals_at: usize,
}

impl Packed {
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// The chunk's bytes, as `pack_reports` wrote them.
    pub fn raw(&self) -> &[u8] {
        &self.raw
    }

    fn template(&self, t: u32) -> (&[u8], u32) {
        let (a, b, marks) = self.templates[t as usize];
        (&self.raw[a..b], marks)
    }

    /// Number `j` of the chunk (`j` < M; the decoder checked the tags).
    fn num(&self, j: usize) -> Num {
        let tag = self.raw[self.tags_at + j];
        let v = &self.raw[self.vals_at + 8 * j..self.vals_at + 8 * j + 8];
        let bits = u64::from_le_bytes([v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]]);
        Num::from_parts(tag, bits).unwrap_or(Num::F64(f64::NAN))
    }

    /// Report `i`'s template and the index of its first number.
    fn item(&self, i: usize) -> (&[u8], usize) {
        let it = self.items[i];
        (self.template(it.template).0, it.first as usize)
    }

    /// Report `i`'s compact JSON text (`i < len()`).
    pub fn text(&self, i: usize) -> Result<String, String> {
        let (t, first) = self.item(i);
        let mut out = Vec::with_capacity(t.len() + 1024);
        for (k, seg) in t.split(|&b| b == MARK).enumerate() {
            if k > 0 {
                // The decoder checked that a template's marks and its reports' numbers agree.
                self.num(first + k - 1)
                    .write(&mut out)
                    .map_err(|e| e.to_string())?;
            }
            out.extend_from_slice(seg);
        }
        String::from_utf8(out).map_err(|e| format!("packed reports: {e}"))
    }

    /// A chunk from its bytes: every count, index, tag and number (finite) is checked and
    /// the templates are UTF-8, so a bad blob is an error here, never a panic or a number
    /// serde_json could not have written. (No checksum: a flipped bit inside a template or
    /// value goes unseen, as in any pickle; a text that no longer decodes as a report is an
    /// error when it is first used.)
    pub fn decode(raw: Vec<u8>) -> Result<Packed, String> {
        let bad = |what: &str| format!("packed reports: {what}");
        let mut r = Reader { buf: &raw, at: 0 };
        if r.take(HEADER.len()).ok() != Some(HEADER) {
            return Err(bad(
                "not a pack_reports blob (no tyreopt-reports-v2 header)",
            ));
        }
        let n_t = r.u32()? as usize;
        let mut templates = Vec::with_capacity(n_t.min(1 << 16));
        for _ in 0..n_t {
            let len = r.u32()? as usize;
            let start = r.at;
            let t = r.take(len)?;
            std::str::from_utf8(t).map_err(|e| bad(&format!("template: {e}")))?;
            let marks = t.iter().filter(|&&b| b == MARK).count();
            templates.push((
                start,
                start + len,
                u32::try_from(marks).map_err(|_| bad("size"))?,
            ));
        }
        let n = r.u32()? as usize;
        let mut items = Vec::with_capacity(n.min(1 << 20));
        let mut first: u64 = 0;
        for _ in 0..n {
            let template = r.u32()?;
            let &(_, _, marks) = templates
                .get(template as usize)
                .ok_or_else(|| bad("template index out of range"))?;
            items.push(Item {
                template,
                first: u32::try_from(first).map_err(|_| bad("too many numbers"))?,
            });
            first += u64::from(marks);
        }
        let m = r.u32()? as usize;
        if m as u64 != first {
            return Err(bad("the number count does not match the templates"));
        }
        let tags_at = r.at;
        let tags = r.take(m)?;
        if tags.iter().any(|&t| t > 3) {
            return Err(bad("unknown number tag"));
        }
        let vals_at = r.at;
        let vals = r.take(m.checked_mul(8).ok_or_else(|| bad("size"))?)?;
        // An f32 is stored in the low 4 bytes; floats are finite (serde_json writes a
        // non-finite one as null, never as a number).
        for (&t, v) in tags.iter().zip(vals.chunks_exact(8)) {
            let bits = u64::from_le_bytes([v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]]);
            match Num::from_parts(t, bits) {
                None => return Err(bad("an f32 value wider than 32 bits")),
                Some(Num::F64(x)) if !x.is_finite() => return Err(bad("a non-finite number")),
                Some(Num::F32(x)) if !x.is_finite() => return Err(bad("a non-finite number")),
                Some(_) => {}
            }
        }
        if r.at != raw.len() {
            return Err(bad("trailing bytes"));
        }
        Ok(Packed {
            raw,
            templates,
            items,
            tags_at,
            vals_at,
        })
    }
}

/// Bounds-checked little-endian reads.
struct Reader<'a> {
    buf: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.buf.len());
        let end = end.ok_or("packed reports: truncated")?;
        let s = &self.buf[self.at..end];
        self.at = end;
        Ok(s)
    }

    fn u32(&mut self) -> Result<u32, String> {
        let b = self.take(4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
}

/// Builds a chunk: reports are added as values, texts, or reports of decoded chunks.
#[derive(Default)]
pub struct Packer {
    templates: Vec<Vec<u8>>,
    index: HashMap<Vec<u8>, u32>,
    items: Vec<u32>,
    nums: Vec<Num>,
    scratch: Vec<u8>,
}

impl Packer {
    fn add_template(&mut self) -> u32 {
        let t = match self.index.get(self.scratch.as_slice()) {
            Some(&t) => t,
            None => {
                let t = u32::try_from(self.templates.len()).unwrap_or(u32::MAX);
                self.templates.push(self.scratch.clone());
                self.index.insert(self.scratch.clone(), t);
                t
            }
        };
        self.items.push(t);
        t
    }

    /// A report value, serialised as serde_json would, with its numbers taken out.
    pub fn push_value<T: Serialize>(&mut self, r: &T) -> Result<(), String> {
        self.scratch.clear();
        let mut ser = serde_json::Serializer::with_formatter(
            &mut self.scratch,
            Capture {
                nums: &mut self.nums,
            },
        );
        r.serialize(&mut ser).map_err(|e| e.to_string())?;
        self.add_template();
        Ok(())
    }

    /// A report as its compact JSON text (kept as it is: a template without numbers). The
    /// text must be valid JSON (`pack_reports` decodes it first), so it holds no raw 0x01.
    pub fn push_text(&mut self, text: &str) {
        self.scratch.clear();
        self.scratch.extend_from_slice(text.as_bytes());
        self.add_template();
    }

    /// Report `i` of a decoded chunk.
    pub fn push_packed(&mut self, p: &Packed, i: usize) {
        let (t, first) = p.item(i);
        let marks = p.template(p.items[i].template).1 as usize;
        self.scratch.clear();
        self.scratch.extend_from_slice(t);
        self.nums.extend((first..first + marks).map(|j| p.num(j)));
        self.add_template();
    }

    pub fn finish(self) -> Result<Vec<u8>, String> {
        let n32 = |n: usize| u32::try_from(n).map_err(|_| "packed reports: too large".to_string());
        let size: usize = self.templates.iter().map(|t| t.len() + 4).sum();
        let mut out = Vec::with_capacity(
            HEADER.len() + 12 + size + 4 * self.items.len() + 9 * self.nums.len(),
        );
        out.extend_from_slice(HEADER);
        out.extend_from_slice(&n32(self.templates.len())?.to_le_bytes());
        for t in &self.templates {
            out.extend_from_slice(&n32(t.len())?.to_le_bytes());
            out.extend_from_slice(t);
        }
        out.extend_from_slice(&n32(self.items.len())?.to_le_bytes());
        for t in &self.items {
            out.extend_from_slice(&t.to_le_bytes());
        }
        out.extend_from_slice(&n32(self.nums.len())?.to_le_bytes());
        out.extend(self.nums.iter().map(|n| n.tag()));
        for n in &self.nums {
            out.extend_from_slice(&n.bits().to_le_bytes());
        }
        Ok(out)
    }
}
