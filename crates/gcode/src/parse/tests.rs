use super::*;
use crate::block::{Arg, BinOp, Expr, Keyword, NamedAddress, OKeyword, OLabel, Procedure};
use alloc::format;
use alloc::vec;
use alloc::vec::Vec;

fn parse(d: Dialect, s: &str) -> Result<Block, ParseError> {
    let mut b = Block::default();
    LineParser::new(d).parse(s.as_bytes(), &mut b).map(|()| b)
}

fn letters(b: &Block) -> Vec<(char, f64)> {
    b.words
        .iter()
        .map(|w| match (w.addr, w.value) {
            (Address::Letter(l), Value::Number(v)) => (l as char, v),
            other => panic!("not a literal letter word: {other:?}"),
        })
        .collect()
}

#[test]
fn words_case_and_blanks_rs274() {
    let b = parse(Dialect::LinuxCnc, "g0x +0. 12 34y 7").unwrap();
    assert_eq!(letters(&b), vec![('G', 0.0), ('X', 0.1234), ('Y', 7.0)]);
    let b = parse(Dialect::LinuxCnc, "N0010 G01 X-1.5 (comment) Y.5 ; rest").unwrap();
    assert_eq!(b.number, Some(10));
    assert_eq!(letters(&b), vec![('G', 1.0), ('X', -1.5), ('Y', 0.5)]);
    assert_eq!(b.comment.as_deref(), Some("rest"));
}

#[test]
fn word_offsets_point_at_the_letter() {
    let b = parse(Dialect::LinuxCnc, "  G1  X10").unwrap();
    assert_eq!(
        (b.words[0].offset, b.words[1].offset, b.words[1].len),
        (2, 6, 3)
    );
}

#[test]
fn comments_per_dialect() {
    assert_eq!(
        parse(Dialect::LinuxCnc, "G1 (a (b) c)").unwrap_err().code,
        Code::NestedComment
    );
    assert_eq!(
        parse(Dialect::LinuxCnc, "G1 (open").unwrap_err().code,
        Code::UnterminatedComment
    );
    assert_eq!(
        parse(Dialect::Fanuc, "G1 X1 (a (b)").unwrap().words.len(),
        2
    );
    // In Siemens mode a bracket is not a comment.
    assert!(parse(Dialect::Siemens, "G1 X1 (a)").is_err());
    assert_eq!(
        parse(Dialect::Siemens, "G1 X1 ; note")
            .unwrap()
            .comment
            .as_deref(),
        Some("note")
    );
}

#[test]
fn strict_numbers_reject_exponents_and_words() {
    let e = parse(Dialect::LinuxCnc, "G1 X1e400").unwrap_err();
    assert_eq!((e.code, e.offset), (Code::BadNumber, 4));
    assert_eq!(
        parse(Dialect::LinuxCnc, "G1 X").unwrap_err().code,
        Code::MissingValue
    );
    assert_eq!(
        parse(Dialect::LinuxCnc, "G1 X.").unwrap_err().code,
        Code::BadNumber
    );
    assert_eq!(
        parse(Dialect::LinuxCnc, "G1 Xinf").unwrap_err().code,
        Code::UnknownWord
    );
    assert_eq!(
        parse(Dialect::LinuxCnc, "G1 X1\0").unwrap_err().code,
        Code::BadChar
    );
    assert_eq!(
        parse(Dialect::LinuxCnc, "G1 X\u{e9}").unwrap_err().code,
        Code::BadChar
    );
    assert_eq!(
        parse(Dialect::LinuxCnc, "G1 X-").unwrap_err().code,
        Code::BadNumber
    );
    assert_eq!(
        parse(Dialect::Fanuc, "G1 X1E5").unwrap_err().code,
        Code::BadNumber
    );
}

#[test]
fn block_delete_percent_and_line_numbers() {
    let b = parse(Dialect::LinuxCnc, "/N5 G1 X1").unwrap();
    assert_eq!((b.delete_level, b.number), (Some(1), Some(5)));
    assert_eq!(
        parse(Dialect::Fanuc, "/2 G1 X1").unwrap().delete_level,
        Some(2)
    );
    assert!(parse(Dialect::LinuxCnc, "%").unwrap().percent);
    assert!(parse(Dialect::Siemens, "%_N_PART_MPF").unwrap().percent);
    let b = parse(Dialect::Fanuc, "O1234 (PART NAME)").unwrap();
    assert!(b.words.is_empty() && b.oword.is_some());
}

#[test]
fn parameters_and_expressions() {
    let b = parse(
        Dialect::LinuxCnc,
        "#1=2 #<depth> = [#1 * 3] G1 X#1 Y-[1+2] Z sin[30]",
    )
    .unwrap();
    assert_eq!(b.assigns.len(), 2);
    assert_eq!(b.assigns[1].target, ParamRef::Named("depth".into()));
    assert_eq!(b.words.len(), 4);
    assert!(matches!(b.words[1].value, Value::Expr(_)));
    let b = parse(Dialect::LinuxCnc, "G1 X[1 + 2 * 3 ** 2 - 4 / 2 mod 3]").unwrap();
    let Value::Expr(root) = b.words[1].value else {
        panic!()
    };
    assert!(matches!(
        b.exprs[root as usize],
        Expr::Binary(BinOp::Sub, _, _)
    ));
}

#[test]
fn expression_errors_have_places() {
    let e = parse(Dialect::LinuxCnc, "G1 X[1+2").unwrap_err();
    assert_eq!(e.code, Code::ExprSyntax);
    let deep = format!("G1 X{}1{}", "[".repeat(200), "]".repeat(200));
    assert_eq!(
        parse(Dialect::LinuxCnc, &deep).unwrap_err().code,
        Code::ExprDepth
    );
    assert_eq!(
        parse(Dialect::LinuxCnc, "G1 X#<a").unwrap_err().message,
        "Named parameter not terminated"
    );
    assert_eq!(
        parse(Dialect::LinuxCnc, "G1 X foo[1]").unwrap_err().code,
        Code::UnknownWord
    );
}

#[test]
fn siemens_addresses_keywords_and_calls() {
    let b = parse(
        Dialect::Siemens,
        "N10 G641 ADIS=0.5 BSPLINE SD=3 X=10 Y20 PL=1.25 SOFT",
    )
    .unwrap();
    assert_eq!(b.number, Some(10));
    assert!(
        b.words
            .iter()
            .any(|w| w.addr == Address::Named(NamedAddress::Adis))
    );
    assert!(
        b.words
            .iter()
            .any(|w| w.addr == Address::Named(NamedAddress::Pl) && w.value == Value::Number(1.25))
    );
    assert_eq!(
        b.keywords.iter().map(|k| k.0).collect::<Vec<_>>(),
        vec![Keyword::Bspline, Keyword::Soft]
    );
    let b = parse(
        Dialect::Siemens,
        "CYCLE832(0.01,_ORI_FINISH,1) MSG(\"hello, world\")",
    )
    .unwrap();
    assert_eq!(b.calls[0].procedure, Procedure::Cycle832);
    assert_eq!(
        b.calls[0].args,
        vec![
            Arg::Number(0.01),
            Arg::Symbol("_ORI_FINISH".into()),
            Arg::Number(1.0)
        ]
    );
    assert_eq!(b.calls[1].args, vec![Arg::Str("hello, world".into())]);
    assert_eq!(
        parse(Dialect::Siemens, "CYCLE832()").unwrap().calls[0].args,
        vec![]
    );
    assert_eq!(
        parse(Dialect::Siemens, "TRAORI").unwrap_err().code,
        Code::Unsupported
    );
    assert_eq!(
        parse(Dialect::Siemens, "R100=5").unwrap_err().code,
        Code::Unsupported
    );
}

#[test]
fn siemens_settings_values_labels_and_statements() {
    use crate::block::{Coord, ParamRef};
    use crate::statement::{Flow, Jump, Search, Target};
    let b = parse(
        Dialect::Siemens,
        "N20 LOOP1: R1=5 R2 = R1*2 X=AC(R1+1) Y=-R2 Z10",
    )
    .unwrap();
    assert_eq!((b.number, b.label.as_deref()), (Some(20), Some("LOOP1")));
    let targets: Vec<&ParamRef> = b.assigns.iter().map(|a| &a.target).collect();
    assert_eq!(targets, [&ParamRef::R(1), &ParamRef::R(2)]);
    let coords: Vec<Coord> = b.words.iter().map(|w| w.coord).collect();
    assert_eq!(coords, [Coord::Absolute, Coord::Modal, Coord::Modal]);
    assert!(matches!(b.words[0].value, Value::Expr(_)));
    assert_eq!(b.words[2].value, Value::Number(10.0));
    let b = parse(Dialect::Siemens, "IF (R1 > 2) AND NOT R3 GOTOB N100 ; back").unwrap();
    let Some(Flow::IfGoto(_, jump)) = b.statement.map(|s| s.flow) else {
        panic!("IF GOTOB expected");
    };
    assert_eq!(
        jump,
        Jump {
            search: Search::Backward,
            target: Target::Number(100)
        }
    );
    let b = parse(Dialect::Siemens, "  for r1 = 1 to r2*2").unwrap();
    let s = b.statement.expect("FOR");
    assert_eq!((s.offset, s.len), (2, 3));
    assert!(matches!(
        s.flow,
        Flow::For {
            var: ParamRef::R(1),
            ..
        }
    ));
    let b = parse(Dialect::Siemens, "N5 MYSUB P=R1").unwrap();
    assert!(matches!(
        b.statement.map(|s| s.flow),
        Some(Flow::Call { name, repeats: Some(_) }) if name == "MYSUB"
    ));
    let b = parse(Dialect::Siemens, "L100 P2").unwrap();
    assert!(matches!(
        b.statement.map(|s| s.flow),
        Some(Flow::Call { name, repeats: Some(Value::Number(2.0)) }) if name == "L100"
    ));
    let b = parse(Dialect::Siemens, "DEF REAL AA, _B=2").unwrap();
    assert!(b.defines);
    assert_eq!(b.assigns.len(), 2);
    // A line's number and label are read without parsing it.
    let head = crate::parse::line_head(b"/ N30 Back_2: G1 X(");
    assert_eq!((head.number, head.label), (Some(30), Some(&b"Back_2"[..])));
}

fn oword(b: &Block) -> (OLabel, OKeyword, usize) {
    let o = b.oword.clone().expect("an O word");
    (o.label, o.keyword, b.oargs.len())
}

#[test]
fn owords_are_recognised() {
    let b = parse(Dialect::LinuxCnc, "o100 sub").unwrap();
    assert_eq!(
        oword(&b),
        (OLabel::Number(Value::Number(100.0)), OKeyword::Sub, 0)
    );
    let b = parse(Dialect::LinuxCnc, "O<Probe Tool> CALL [1] [#2+1] #3 (why)").unwrap();
    assert_eq!(
        oword(&b),
        (OLabel::Name("probetool".into()), OKeyword::Call, 3)
    );
    assert_eq!(b.comment.as_deref(), Some("why"));
    let b = parse(Dialect::LinuxCnc, "N10 o[#1+2] if [#1 gt 2] ; note").unwrap();
    assert!(matches!(
        oword(&b),
        (OLabel::Number(Value::Expr(_)), OKeyword::If, 1)
    ));
    let b = parse(Dialect::LinuxCnc, "o<053o110>  else").unwrap();
    assert_eq!(
        oword(&b),
        (OLabel::Name("053o110".into()), OKeyword::Else, 0)
    );
    // Blanks inside numbers: `1 2 3` is one argument.
    let b = parse(Dialect::LinuxCnc, "o1 call 1 2 3").unwrap();
    assert_eq!(b.oargs, vec![Value::Number(123.0)]);
    let b = parse(Dialect::LinuxCnc, "o1 endsub [3*4]").unwrap();
    assert_eq!(oword(&b).2, 1);
    for kw in [
        "return",
        "elseif [1]",
        "endif",
        "while [1]",
        "endwhile",
        "do",
        "repeat [2]",
        "endrepeat",
        "break",
        "continue",
    ] {
        assert!(
            parse(Dialect::LinuxCnc, &format!("o7 {kw}")).is_ok(),
            "{kw}"
        );
    }
    // A numbered program (Fanuc style), in both dialects.
    let b = parse(Dialect::LinuxCnc, "O1 (Example 1) ; main").unwrap();
    assert_eq!(
        oword(&b),
        (OLabel::Number(Value::Number(1.0)), OKeyword::Program, 0)
    );
    let b = parse(Dialect::Fanuc, "O1234 (PART NAME)").unwrap();
    assert_eq!(
        oword(&b),
        (OLabel::Number(Value::Number(1234.0)), OKeyword::Program, 0)
    );
}

#[test]
fn oword_misuse_is_a_syntax_error() {
    let code = |s: &str| parse(Dialect::LinuxCnc, s).unwrap_err();
    let e = code("o100 call [1] G1 X2");
    assert_eq!((e.code, e.offset), (Code::ControlFlow, 14));
    assert_eq!(code("G1 X1 o100 call").code, Code::ControlFlow);
    assert_eq!(code("o100 endif [1]").code, Code::ControlFlow);
    assert_eq!(code("o100 if").code, Code::MissingValue);
    assert_eq!(code("o100 return [1] [2]").code, Code::ControlFlow);
    assert_eq!(code("o100 frobnicate").code, Code::UnknownWord);
    assert_eq!(code("o<x>").code, Code::ControlFlow);
    assert_eq!(code("o sub").code, Code::ControlFlow);
    assert_eq!(code("o<x call").code, Code::ExprSyntax);
    let many = format!("o1 call {}", "[1] ".repeat(31));
    assert_eq!(code(&many).code, Code::ControlFlow);
}

#[test]
fn polar_words_are_linuxcnc_words() {
    let b = parse(Dialect::LinuxCnc, "G1 @1.5 ^ 45").unwrap();
    let words: Vec<_> = b.words.iter().map(|w| w.addr).collect();
    assert_eq!(
        words,
        [b'G', b'@', b'^'].map(Address::Letter).to_vec(),
        "{b:?}"
    );
    assert!(parse(Dialect::Fanuc, "G1 @1").is_err());
}
