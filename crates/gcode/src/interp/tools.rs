//! G10 L1 and G10 L10: the running tool table (LinuxCNC's `convert_setup_tool`). The table
//! starts as the machine file's; a change holds for the rest of the program, and the tool
//! length in use changes only with the next G43.

use super::*;
use crate::config::Tool;

impl Interpreter {
    /// `G10 L1 P<tool> [Z<length>] [R<radius>] [Q<orientation>] [I J]`: sets the tool's entry.
    /// `G10 L10` sets the length so that the current point gets the Z given, as if the
    /// tool were in use. I, J (lathe angles) and Q (lathe orientation, checked) do not change a
    /// mill's path.
    pub(super) fn g10_tool(
        &mut self,
        ctx: &Ctx<'_>,
        w: &mut Words,
        st: &mut State,
        at: At,
        l10: bool,
    ) -> BlockResult {
        let name = if l10 { "G10 L10" } else { "G10 L1" };
        let p_at = w.at(Address::Letter(b'P')).unwrap_or(at);
        let number = w
            .take(b'P')
            .and_then(whole_number)
            .filter(|&n| n > 0)
            .ok_or_else(|| {
                ctx.err(
                    Code::MissingWord,
                    p_at,
                    format!("{name} needs P<tool number> (a positive integer)"),
                )
            })?;
        for letter in *b"XYABC" {
            if let Some(a) = w.at(Address::Letter(letter)) {
                return Err(ctx.err(
                    Code::Unsupported,
                    a,
                    format!(
                        "{name} {}: contour's tools have only a length (Z) and a radius (R)",
                        letter as char
                    ),
                ));
            }
        }
        if !b"ZRQIJ".iter().any(|&l| w.has(l)) {
            return Err(ctx.err(
                Code::MissingWord,
                at,
                "G10 L1 without offsets has no effect",
            ));
        }
        if let Some(q_at) = w.at(Address::Letter(b'Q')) {
            let q = w.take(b'Q').unwrap_or(0.0);
            let Some(q) = whole_number(q) else {
                return Err(ctx.err(Code::MissingWord, q_at, "Q number in G10 is not an integer"));
            };
            if q > 9 {
                return Err(ctx.err(Code::MissingWord, q_at, "Invalid tool orientation"));
            }
        }
        w.take(b'I');
        w.take(b'J');
        let length_mm = w.take(b'Z').map(|z| {
            let z_mm = z * st.lin_scale();
            if l10 {
                let work = st.work_offsets.get(st.coord).map_or(0.0, |o| o[2]);
                st.pos[2] - work - st.g92[2] - z_mm
            } else {
                z_mm
            }
        });
        let diameter_mm = w.take(b'R').map(|r| 2.0 * r * st.lin_scale());
        let tools = alloc::rc::Rc::make_mut(&mut st.tools);
        let index = match tools.iter().position(|t| t.number == number) {
            Some(i) => i,
            None if self.config.tools.is_empty() => {
                self.warnings.push(Diagnostic::warning(
                    Code::MissingWord,
                    ctx.span(p_at),
                    format!("the machine has no tool table: {name} adds tool {number}"),
                ));
                tools.push(Tool {
                    number,
                    length_mm: 0.0,
                    diameter_mm: 0.0,
                });
                tools.len() - 1
            }
            None => {
                return Err(ctx.err(
                    Code::MissingWord,
                    p_at,
                    format!("tool {number} is not in the machine's tool table"),
                ));
            }
        };
        if let Some(length_mm) = length_mm {
            tools[index].length_mm = length_mm;
        }
        if let Some(diameter_mm) = diameter_mm {
            tools[index].diameter_mm = diameter_mm;
        }
        Ok(())
    }
}
