"""A checker and runner for the IEC 61131-3 Structured Text subset that `inshape export --format st` uses.

No ST compiler is packaged for Debian, so the tests check the generated FUNCTION_BLOCK against the
grammar of the subset it uses (IEC 61131-3 3rd ed., Part 3 section 7.3 "Structured Text"):

  pou        := FUNCTION_BLOCK id var_block* stmt* END_FUNCTION_BLOCK
              | PROGRAM id (VAR [CONSTANT] decl* END_VAR)* stmt* END_PROGRAM   (the test bench)
  var_block  := (VAR_INPUT | VAR_OUTPUT | VAR [CONSTANT]) decl* END_VAR
  decl       := id {',' id} ':' type [':=' init] ';'
  type       := LREAL | BOOL | DWORD | DINT | LINT | ARRAY '[' int '..' int ']' OF elementary
  stmt       := target ':=' expr ';' | IF expr THEN stmt* {ELSIF expr THEN stmt*} [ELSE stmt*] END_IF ';'
              | FOR id ':=' expr TO expr DO stmt* END_FOR ';'
              | instance '(' input ':=' expr {',' input ':=' expr} ')' ';'     (formal call of a block)
  expr       := precedence of Table 71: OR < XOR < AND < (= <>) < (< > <= >=) < (+ -) < (* / MOD)
                < unary (- NOT) < primary; primary := literal | id ['[' expr ']'] | instance '.' output
                | call | '(' expr ')'

and the semantic rules a strict compiler enforces: every name declared once; no assignment to
inputs or constants; array subscripts only on arrays, with integer indices; strong typing (no
implicit mixing of LREAL with integers or of LINT with DINT; untyped literals adapt); the standard
functions ABS, MAX, MIN, LIMIT and the conversions LINT_TO_DINT, DINT_TO_LINT, LINT_TO_LREAL only; the
hoisting block (run-time retuning) adds SQRT, EXP, SIN, COS (IEC 61131-3 3rd ed. Table 28, "standard
functions of one numeric variable") and DINT_TO_LREAL, LREAL_TO_DINT (Table 22, "type conversion
functions"; a real-to-integer conversion rounds to the nearest integer, 6.6.2.5.6; the generated
code corrects the result to floor() whichever way a runtime rounds, and the translator can run with
truncation too: REAL_TO_INT_MODE).
Real literals need a decimal point and must fit single precision (0, or a magnitude in [FLT_MIN,
FLT_MAX]); a FOR loop may not run exactly one iteration when its bounds are constant, nor assign in
its body what its bounds or control variable read: MatIEC (Beremiz, OpenPLC) rejects such literals and
runs such loops differently (FLT_MAX, FOR_MODE below; scripts/plc-check runs the real compiler).

TcUnit mode (Checker(..., tcunit=True)), for the optional TcUnit test bench only (`--st-test tcunit`),
clearly apart from the portable subset: the POU may be `FUNCTION_BLOCK id EXTENDS TcUnit.FB_TestSuite`
(VAR blocks only, as the PROGRAM), and these statements of TcUnit's API are allowed, with their formal
parameters in TcUnit's order (https://tcunit.org, TcUnit's FB_TestSuite methods):
  TEST('name'); TEST_FINISHED();
  AssertEquals_LREAL(Expected := e, Actual := e, Delta := e, Message := 'text');
  AssertEquals_DINT(Expected := e, Actual := e, Message := 'text');
with 'text' a string literal (no '$' escapes). A local may not shadow what FB_TestSuite declares.
The translator records the calls (instance._tcunit: tests, asserts with pass/fail, finished).

It then translates the checked block into Python (IEEE doubles for LREAL, Python ints for the
integer types) so the tests can run it against the C++ filter sample by sample.
"""

import math
import re

KEYWORDS = {
    "FUNCTION_BLOCK", "END_FUNCTION_BLOCK", "VAR_INPUT", "VAR_OUTPUT", "VAR", "CONSTANT", "END_VAR", "ARRAY",
    "OF", "IF", "THEN", "ELSIF", "ELSE", "END_IF", "FOR", "TO", "DO", "END_FOR", "AND", "OR", "XOR", "NOT",
    "MOD", "TRUE", "FALSE", "PROGRAM", "END_PROGRAM", "EXTENDS",
}
# TcUnit mode: the calls allowed and FB_TestSuite's own variables (a local must not shadow them).
TCUNIT_ASSERTS = {"AssertEquals_LREAL": ("Expected", "Actual", "Delta", "Message"),
                  "AssertEquals_DINT": ("Expected", "Actual", "Message")}
TCUNIT_INHERITED = {"INSTANCEPATH", "GETCURRENTTASKINDEX", "NUMBEROFTESTS", "TESTS", "TESTDUPLICATENAMETRIGGER",
                    "TESTCYCLECOUNTINDEX", "ASSERTRESULTS", "ASSERTARRAYRESULTS", "ADSASSERTMESSAGEFORMATTER",
                    "ASSERTMESSAGEFORMATTER", "STARTEDAT", "DURATION", "NUMBEROFORDEREDTESTS"}
ELEMENTARY = {"LREAL", "BOOL", "DWORD", "DINT", "LINT"}
INTEGER = {"DINT", "LINT", "DWORD"}
FUNCTIONS = {"ABS", "MAX", "MIN", "LIMIT", "LINT_TO_DINT", "DINT_TO_LINT", "LINT_TO_LREAL",
             "SQRT", "EXP", "SIN", "COS", "DINT_TO_LREAL", "LREAL_TO_DINT"}
# Standard function names of IEC 61131-3 (3rd ed. Tables 22-36: conversion, numerical, arithmetic,
# bit-shift, selection, comparison and character-string functions): a strict compiler refuses a
# variable that shadows one, so the generated code must not declare any (case-insensitive).
STANDARD_NAMES = FUNCTIONS | {
    "ADD", "SUB", "MUL", "DIV", "EXPT", "MOVE", "LN", "LOG", "TAN", "ASIN", "ACOS", "ATAN", "ATAN2", "TRUNC",
    "SHL", "SHR", "ROL", "ROR", "SEL", "MUX", "GT", "GE", "EQ", "LE", "LT", "NE", "LEN", "LEFT", "RIGHT", "MID",
    "CONCAT", "INSERT", "DELETE", "REPLACE", "FIND",
}
# Real literals must fit single precision (IEEE binary32: 0 or a magnitude in [FLT_MIN, FLT_MAX]).
# MatIEC, the compiler of Beremiz and OpenPLC, reads every real literal with strtof (its
# extract_real_value in stage3/constant_folding.cc picks strtof whatever real64_t is) and refuses
# one strtof reports out of range: `ABS(x) > 1.7976931348623157E308` is "Data type mismatch", a
# LREAL constant `:= 1.0E-50` "incompatible data type". (The C it generates copies the literal's
# text, so a literal inside the range keeps its double value.)
FLT_MAX = 3.4028234663852886e38
FLT_MIN = 1.1754943508222875e-38
# How the translator runs FOR: "iec" (IEC 61131-3 7.3.3.4.2: FOR J := a TO b runs for J = a..b, once
# when a = b) or "matiec" (MatIEC since its commit 8a06b3b of 2024, "Add CONTINUE statement": the
# loop is `J := a; while (J < b) { if (not first) J := J + 1; body }`, which runs J = a..b when a < b
# and not at all when a = b). The generated code must give the same result either way: a FOR whose
# bounds are constant and equal is refused, and the tests run every block in both modes.
FOR_MODE = "iec"
# How the translator runs LREAL_TO_DINT: "round" (IEC 61131-3 6.6.2.5.6: to the nearest, ties away from
# zero) or "trunc" (as some runtimes do); the generated code must give the same result either way.
REAL_TO_INT_MODE = "round"

TOKEN = re.compile(r"""
    (?P<ws>\s+) | (?P<comment>\(\*.*?\*\)) |
    (?P<hex>16\#[0-9A-Fa-f_]+) | (?P<string>'[^'$\\\n]*') |
    (?P<real>\d+\.\d+(?:[Ee][+-]?\d+)?) |
    (?P<int>\d+) |
    (?P<id>[A-Za-z_][A-Za-z0-9_]*) |
    (?P<op>:=|<=|>=|<>|\.\.|[-+*/=<>()\[\],;:.])
""", re.VERBOSE | re.DOTALL)


class STError(Exception):
    pass


def tokenize(text):
    pos, out = 0, []
    while pos < len(text):
        m = TOKEN.match(text, pos)
        if not m:
            line = text.count("\n", 0, pos) + 1
            raise STError(f"line {line}: unexpected character {text[pos]!r}")
        pos = m.end()
        kind = m.lastgroup
        if kind in ("ws", "comment"):
            continue
        line = text.count("\n", 0, m.start()) + 1
        value = m.group()
        if kind == "real":
            x = abs(float(value))
            if x != 0.0 and not FLT_MIN <= x <= FLT_MAX:
                raise STError(f"line {line}: real literal {value} is outside single precision's range "
                              f"[{FLT_MIN!r}, {FLT_MAX!r}] (MatIEC reads real literals with strtof and rejects it)")
        if kind == "id":
            if "__" in value or value.endswith("_"):
                raise STError(f"line {line}: identifier {value!r} has '__' or a trailing '_'")
            if value.upper() in KEYWORDS:
                kind = "kw"
                value = value.upper()
        out.append((kind, value, line))
    out.append(("eof", "", -1))
    return out


class Checker:
    """Parses, type-checks and translates one FUNCTION_BLOCK."""

    def __init__(self, text, blocks=None, tcunit=False):
        self.tcunit = tcunit  # accept the TcUnit test suite (EXTENDS + TcUnit's calls); see the module doc
        self.blocks = {b.name: b for b in (blocks or [])}  # FUNCTION_BLOCK types a PROGRAM may instantiate
        self.toks = tokenize(text)
        self.i = 0
        self.vars = {}  # name -> dict(kind, type, array(lo, hi) or None, init)
        self.py = []    # translated body lines
        self.counts = {"statements": 0, "if": 0, "for": 0, "calls": 0}
        self.parse_pou()

    # ---- token helpers
    def peek(self, k=0):
        return self.toks[self.i + k]

    def take(self, value=None, kind=None):
        t = self.toks[self.i]
        if (value is not None and t[1] != value) or (kind is not None and t[0] != kind):
            raise STError(f"line {t[2]}: expected {value or kind}, got {t[1]!r}")
        self.i += 1
        return t

    def at(self, value):
        return self.toks[self.i][1] == value

    # ---- declarations
    def parse_pou(self):
        self.pou = self.take()[1]
        if self.pou not in ("FUNCTION_BLOCK", "PROGRAM"):
            raise STError(f"expected FUNCTION_BLOCK or PROGRAM, got {self.pou}")
        self.name = self.take(kind="id")[1]
        self.extends = None
        if self.at("EXTENDS"):
            line = self.take("EXTENDS")[2]
            base = self.take(kind="id")[1]
            self.take(".")
            base += "." + self.take(kind="id")[1]
            if not self.tcunit or self.pou != "FUNCTION_BLOCK" or base != "TcUnit.FB_TestSuite":
                raise STError(f"line {line}: EXTENDS {base} is an OOP extension outside the portable subset "
                              "(only TcUnit mode accepts FUNCTION_BLOCK ... EXTENDS TcUnit.FB_TestSuite)")
            self.extends = base
        while self.peek()[1] in ("VAR_INPUT", "VAR_OUTPUT", "VAR"):
            if (self.pou == "PROGRAM" or self.extends) and self.peek()[1] != "VAR":
                raise STError("the PROGRAM subset has VAR blocks only")
            self.parse_var_block()
        end = "END_" + self.pou
        body = self.parse_statements({end}, 0)
        self.take(end)
        self.take(kind="eof")
        self.py = body

    def parse_var_block(self):
        kw = self.take()[1]
        kind = {"VAR_INPUT": "input", "VAR_OUTPUT": "output", "VAR": "local"}[kw]
        if kw == "VAR" and self.at("CONSTANT"):
            self.take()
            kind = "constant"
        while not self.at("END_VAR"):
            names = [self.take(kind="id")[1]]
            while self.at(","):
                self.take(",")
                names.append(self.take(kind="id")[1])
            self.take(":")
            typ, arr = self.parse_type()
            init = None
            if typ in self.blocks and (self.at(":=") or kind != "local"):
                raise STError(f"block instance {names[0]} must be a plain VAR without initial value")
            if self.at(":="):
                self.take(":=")
                init = self.parse_init(typ, arr)
            elif kind == "constant":
                raise STError(f"constant {names[0]} has no value")
            self.take(";")
            for n in names:
                if n in self.vars:
                    raise STError(f"{n} declared twice")
                if n.upper() in STANDARD_NAMES:
                    raise STError(f"{n} shadows the standard function {n.upper()}")
                if self.extends and n.upper() in TCUNIT_INHERITED:
                    raise STError(f"{n} shadows a variable of TcUnit.FB_TestSuite")
                self.vars[n] = {"kind": kind, "type": typ, "array": arr, "init": init}
        self.take("END_VAR")

    def parse_type(self):
        if self.at("ARRAY"):
            self.take("ARRAY")
            self.take("[")
            lo = int(self.take(kind="int")[1])
            self.take("..")
            hi = int(self.take(kind="int")[1])
            self.take("]")
            self.take("OF")
            elem = self.take(kind="id")[1]
            if elem not in ELEMENTARY or hi < lo:
                raise STError(f"bad array type ARRAY[{lo}..{hi}] OF {elem}")
            return elem, (lo, hi)
        t = self.take(kind="id")
        if t[1] in self.blocks:
            return t[1], None
        if t[1] not in ELEMENTARY:
            raise STError(f"line {t[2]}: type {t[1]} is not in the subset {sorted(ELEMENTARY)}")
        return t[1], None

    def parse_literal(self, typ):
        neg = 1
        if self.at("-"):
            self.take("-")
            neg = -1
        kind, value, line = self.take()
        if typ == "LREAL":
            if kind != "real":
                raise STError(f"line {line}: LREAL value {value} needs a decimal point")
            return neg * float(value)
        if typ == "BOOL":
            if value not in ("TRUE", "FALSE"):
                raise STError(f"line {line}: bad BOOL {value}")
            return value == "TRUE"
        if kind == "int":
            return neg * int(value)
        if kind == "hex":
            return neg * int(value[3:].replace("_", ""), 16)
        raise STError(f"line {line}: bad {typ} literal {value}")

    def parse_init(self, typ, arr):
        if arr is None:
            return self.parse_literal(typ)
        self.take("[")
        vals = [self.parse_literal(typ)]
        while self.at(","):
            self.take(",")
            vals.append(self.parse_literal(typ))
        self.take("]")
        if len(vals) != arr[1] - arr[0] + 1:
            raise STError(f"array initializer has {len(vals)} values for {arr[1] - arr[0] + 1} elements")
        return vals

    # ---- statements (translated to Python lines with indentation)
    def parse_statements(self, stops, ind):
        lines = []
        while self.peek()[1] not in stops:
            lines += self.parse_statement(ind)
        return lines

    def parse_statement(self, ind):
        pad = "    " * ind
        t = self.peek()
        self.counts["statements"] += 1
        if t[1] == "IF":
            self.counts["if"] += 1
            self.take("IF")
            cond = self.expect_bool(self.parse_expr())
            self.take("THEN")
            out = [f"{pad}if {cond}:"] + (self.parse_statements({"ELSIF", "ELSE", "END_IF"}, ind + 1) or [pad + "    pass"])
            while self.at("ELSIF"):
                self.take("ELSIF")
                cond = self.expect_bool(self.parse_expr())
                self.take("THEN")
                out += [f"{pad}elif {cond}:"] + (self.parse_statements({"ELSIF", "ELSE", "END_IF"}, ind + 1) or [pad + "    pass"])
            if self.at("ELSE"):
                self.take("ELSE")
                out += [f"{pad}else:"] + (self.parse_statements({"END_IF"}, ind + 1) or [pad + "    pass"])
            self.take("END_IF")
            self.take(";")
            return out
        if t[1] == "FOR":
            self.counts["for"] += 1
            self.take("FOR")
            var = self.take(kind="id")[1]
            v = self.lookup(var, t[2])
            if v["type"] not in ("DINT", "LINT") or v["array"] or v["kind"] in ("constant", "input"):
                raise STError(f"line {t[2]}: FOR variable {var} must be a local integer")
            self.take(":=")
            lo = self.expect_type(self.parse_expr(), v["type"], t[2])
            self.take("TO")
            hi = self.expect_type(self.parse_expr(), v["type"], t[2])
            self.take("DO")
            cl, ch = self.constant_value(lo), self.constant_value(hi)
            if cl is not None and cl == ch:
                raise STError(f"line {t[2]}: FOR {var} runs a single iteration ({cl} TO {ch}): MatIEC runs it "
                              "zero times (its loop tests the control variable < the end before the first pass)")
            body = self.parse_statements({"END_FOR"}, ind + 1) or [pad + "    pass"]
            self.take("END_FOR")
            self.take(";")
            # MatIEC evaluates the end again before every pass, IEC once: the body must not change
            # what the bounds read, nor the control variable (IEC 61131-3 7.3.3.4.2).
            read = set(re.findall(r"\bs\.(\w+)", f"{lo} {hi}")) | {var}
            for b in body:
                m = re.match(r"\s*(?:for )?s\.(\w+)", b)
                if m and m.group(1) in read:
                    raise STError(f"line {t[2]}: the body of FOR {var} assigns {m.group(1)}, which the loop's "
                                  "control or bounds use")
            return [f"{pad}for s.{var} in _for_range({lo}, {hi}):"] + body
        # assignment, or a call of a block instance (or, in TcUnit mode, of TcUnit's API)
        name, line = self.take(kind="id")[1:]
        if self.extends and name in ("TEST", "TEST_FINISHED") + tuple(TCUNIT_ASSERTS):
            return self.tcunit_call(name, line, pad)
        v = self.lookup(name, line)
        if v["type"] in self.blocks:
            return self.fb_call(name, self.blocks[v["type"]], line, pad)
        if v["kind"] in ("constant", "input"):
            raise STError(f"line {line}: assignment to {v['kind']} {name}")
        target = f"s.{name}"
        if self.at("["):
            if not v["array"]:
                raise STError(f"line {line}: {name} is not an array")
            self.take("[")
            idx = self.expect_int(self.parse_expr(), line)
            self.take("]")
            target = f"s.{name}[({idx}) - {v['array'][0]}]"
        elif v["array"]:
            raise STError(f"line {line}: whole-array assignment to {name}")
        self.take(":=")
        value = self.expect_type(self.parse_expr(), v["type"], line)
        self.take(";")
        return [f"{pad}{target} = {value}"]

    HELPERS = {
        "_max": lambda a, b: b if a < b else a,   # std::max
        "_min": lambda a, b: b if b < a else a,   # std::min
        "_mod": lambda a, b: int(abs(a) % abs(b)) * (1 if a >= 0 else -1),  # truncating, as IEC/C
        "_div": lambda a, b: int(a / b),
    }

    def constant_value(self, code):
        """The value of a translated expression that reads only literals and scalar constants, else None."""
        class Constants:
            pass
        c = Constants()
        for n, v in self.vars.items():
            if v["kind"] == "constant" and not v["array"]:
                setattr(c, n, v["init"])
        try:
            return eval(code, dict(self.HELPERS), {"s": c})  # noqa: S307 - our own checked translation
        except Exception:  # a variable (not a constant): known at run time only
            return None

    def lookup(self, name, line):
        if name not in self.vars:
            raise STError(f"line {line}: {name} is not declared")
        return self.vars[name]

    # ---- expressions: return (python_code, type); type "INT"/"REAL" for untyped literals
    def expect_type(self, e, typ, line):
        code, t = e
        ok = t == typ or (t == "INT" and typ in INTEGER) or (t == "REAL" and typ == "LREAL")
        if not ok:
            raise STError(f"line {line}: {t} where {typ} is needed (no implicit conversion)")
        return code

    def expect_bool(self, e):
        if e[1] != "BOOL":
            raise STError(f"line {self.peek()[2]}: condition of type {e[1]}")
        return e[0]

    def expect_int(self, e, line):
        if e[1] not in INTEGER | {"INT"}:
            raise STError(f"line {line}: index of type {e[1]}")
        return e[0]

    @staticmethod
    def unify(a, b, line, what):
        ta, tb = a[1], b[1]
        if ta == tb:
            return ta
        for lit, family in (("INT", INTEGER), ("REAL", {"LREAL"})):
            if ta == lit and tb in family:
                return tb
            if tb == lit and ta in family:
                return ta
        raise STError(f"line {line}: {what} of {ta} and {tb}")

    def parse_expr(self):
        return self.binary(0)

    LEVELS = [["OR"], ["XOR"], ["AND"], ["=", "<>"], ["<", ">", "<=", ">="], ["+", "-"], ["*", "/", "MOD"]]

    def binary(self, level):
        if level == len(self.LEVELS):
            return self.unary()
        left = self.binary(level + 1)
        while self.peek()[1] in self.LEVELS[level]:
            op, line = self.take()[1:3]
            right = self.binary(level + 1)
            t = self.unify(left, right, line, f"'{op}'")
            if op in ("OR", "XOR", "AND"):
                if t not in ("BOOL", "DWORD", "INT"):
                    raise STError(f"line {line}: {op} on {t}")
                py = {"OR": "or" if t == "BOOL" else "|", "XOR": "!=" if t == "BOOL" else "^",
                      "AND": "and" if t == "BOOL" else "&"}[op]
                left = (f"({left[0]} {py} {right[0]})", t)
            elif op in ("=", "<>", "<", ">", "<=", ">="):
                py = {"=": "==", "<>": "!="}.get(op, op)
                left = (f"({left[0]} {py} {right[0]})", "BOOL")
            else:
                if t == "BOOL":
                    raise STError(f"line {line}: arithmetic on BOOL")
                if op == "MOD":
                    if t not in INTEGER | {"INT"}:
                        raise STError(f"line {line}: MOD on {t}")
                    left = (f"_mod({left[0]}, {right[0]})", t)
                elif op == "/":
                    left = (f"({left[0]} / {right[0]})" if t in ("LREAL", "REAL") else f"_div({left[0]}, {right[0]})", t)
                else:
                    left = (f"({left[0]} {op} {right[0]})", t)
        return left

    def unary(self):
        if self.at("-"):
            line = self.take("-")[2]
            code, t = self.unary()
            if t == "BOOL":
                raise STError(f"line {line}: negated BOOL")
            return (f"(-{code})", t)
        if self.at("NOT"):
            line = self.take("NOT")[2]
            code, t = self.unary()
            if t != "BOOL":
                raise STError(f"line {line}: NOT on {t}")
            return (f"(not {code})", t)
        return self.primary()

    def primary(self):
        kind, value, line = self.take()
        if kind == "real":
            return (repr(float(value)), "REAL")
        if kind == "int":
            return (value, "INT")
        if kind == "hex":
            return (str(int(value[3:].replace("_", ""), 16)), "INT")
        if value in ("TRUE", "FALSE"):
            return (str(value == "TRUE"), "BOOL")
        if value == "(":
            e = self.parse_expr()
            self.take(")")
            return (f"({e[0]})", e[1])
        if kind != "id":
            raise STError(f"line {line}: unexpected {value!r}")
        if self.at("("):
            return self.call(value, line)
        v = self.lookup(value, line)
        if self.at("["):
            if not v["array"]:
                raise STError(f"line {line}: {value} is not an array")
            self.take("[")
            idx = self.expect_int(self.parse_expr(), line)
            self.take("]")
            return (f"s.{value}[({idx}) - {v['array'][0]}]", v["type"])
        if v["array"]:
            raise STError(f"line {line}: array {value} used as a value")
        if v["type"] in self.blocks:
            self.take(".")
            member = self.take(kind="id")[1]
            mv = self.blocks[v["type"]].vars.get(member)
            if mv is None or mv["kind"] != "output":
                raise STError(f"line {line}: {member} is not an output of {v['type']}")
            return (f"s.{value}.{member}", mv["type"])
        return (f"s.{value}", v["type"])

    def fb_call(self, inst, block, line, pad):
        """inst(Input := expr, ...); -- formal call with inputs only."""
        self.counts["calls"] += 1
        self.take("(")
        out = []
        seen = set()
        while not self.at(")"):
            pname = self.take(kind="id")[1]
            pv = block.vars.get(pname)
            if pv is None or pv["kind"] != "input" or pname in seen:
                raise STError(f"line {line}: {pname} is not an input of {block.name} (or given twice)")
            seen.add(pname)
            self.take(":=")
            out.append(f"{pad}s.{inst}.{pname} = {self.expect_type(self.parse_expr(), pv['type'], line)}")
            if not self.at(")"):
                self.take(",")
        self.take(")")
        self.take(";")
        return out + [f"{pad}s.{inst}.run()"]

    def tcunit_call(self, name, line, pad):
        """TcUnit mode: TEST('name'); TEST_FINISHED(); AssertEquals_<T>(formal parameters in order)."""
        self.counts["calls"] += 1
        self.take("(")
        if name == "TEST":
            text = self.take(kind="string")[1]
            self.take(")")
            self.take(";")
            return [f"{pad}s._tcunit['tests'].append({text})"]
        if name == "TEST_FINISHED":
            self.take(")")
            self.take(";")
            return [f"{pad}s._tcunit['finished'] += 1"]
        typ = name.split("_")[1]
        args = {}
        for k, pname in enumerate(TCUNIT_ASSERTS[name]):
            if k:
                self.take(",")
            self.take(pname)
            self.take(":=")
            if pname == "Message":
                args[pname] = self.take(kind="string")[1]
            else:
                args[pname] = self.expect_type(self.parse_expr(), typ, line)
        self.take(")")
        self.take(";")
        delta = args.get("Delta", "0")
        # TcUnit: equal to within a positive delta, |expected - actual| <= delta
        return [f"{pad}s._tcunit['asserts'].append(({name!r}, {args['Message']}, {args['Expected']}, {args['Actual']}, "
                f"abs({args['Expected']} - {args['Actual']}) <= {delta}))"]

    def call(self, fn, line):
        if fn not in FUNCTIONS:
            raise STError(f"line {line}: {fn} is not a function of the subset")
        self.counts["calls"] += 1
        self.take("(")
        args = [self.parse_expr()]
        while self.at(","):
            self.take(",")
            args.append(self.parse_expr())
        self.take(")")
        arity = {"ABS": 1, "MAX": 2, "MIN": 2, "LIMIT": 3}.get(fn, 1)
        if len(args) != arity:
            raise STError(f"line {line}: {fn} takes {arity} arguments")
        if fn in ("LINT_TO_DINT", "LINT_TO_LREAL"):
            code = self.expect_type(args[0], "LINT", line)
            return (f"_to_dint({code})", "DINT") if fn == "LINT_TO_DINT" else (f"float({code})", "LREAL")
        if fn == "DINT_TO_LINT":
            return (self.expect_type(args[0], "DINT", line), "LINT")
        if fn == "DINT_TO_LREAL":
            return (f"float({self.expect_type(args[0], 'DINT', line)})", "LREAL")
        if fn == "LREAL_TO_DINT":
            return (f"_real_to_dint({self.expect_type(args[0], 'LREAL', line)})", "DINT")
        if fn in ("SQRT", "EXP", "SIN", "COS"):
            return (f"_math.{fn.lower()}({self.expect_type(args[0], 'LREAL', line)})", "LREAL")
        t = args[0][1]
        for a in args[1:]:
            t = self.unify((None, t), a, line, fn)
        if t == "BOOL":
            raise STError(f"line {line}: {fn} on BOOL")
        codes = [a[0] for a in args]
        if fn == "ABS":
            return (f"abs({codes[0]})", t)
        if fn == "MAX":  # IEC MAX/MIN on two values; ties return either (equal) value
            return (f"_max({codes[0]}, {codes[1]})", t)
        if fn == "MIN":
            return (f"_min({codes[0]}, {codes[1]})", t)
        return (f"_min(_max({codes[1]}, {codes[0]}), {codes[2]})", t)  # LIMIT(MN, IN, MX)

    # ---- running
    def instance(self):
        """A Python object running the block: set inputs, call .run(), read outputs."""
        src = ["def _body(s):"] + ["    " + line for line in self.py] + ["    pass"]
        env = dict(self.HELPERS)
        env.update({
            "_for_range": self._for_range,
            "_to_dint": self._to_dint,
            "_real_to_dint": self._real_to_dint,
            "_math": math,
        })
        exec("\n".join(src), env)  # noqa: S102 - our own checked translation
        body = env["_body"]
        vars_ = self.vars
        blocks = self.blocks

        class Instance:
            def __init__(self):
                self._tcunit = {"tests": [], "asserts": [], "finished": 0}
                for n, v in vars_.items():
                    if v["type"] in blocks:
                        setattr(self, n, blocks[v["type"]].instance())
                        continue
                    zero = {"LREAL": 0.0, "BOOL": False}.get(v["type"], 0)
                    if v["array"]:
                        size = v["array"][1] - v["array"][0] + 1
                        setattr(self, n, list(v["init"]) if v["init"] is not None else [zero] * size)
                    else:
                        setattr(self, n, v["init"] if v["init"] is not None else zero)

            def run(self):
                body(self)

        return Instance()

    @staticmethod
    def _for_range(lo, hi):
        if FOR_MODE == "matiec":
            return range(lo, hi + 1) if lo < hi else range(0)
        return range(lo, hi + 1)

    @staticmethod
    def _real_to_dint(x):
        if not -2.0**31 <= x < 2.0**31:
            raise STError(f"LREAL_TO_DINT overflow: {x}")
        if REAL_TO_INT_MODE == "trunc":
            return int(x)
        return int(math.floor(abs(x) + 0.5)) * (1 if x >= 0 else -1)

    @staticmethod
    def _to_dint(x):
        if not -2**31 <= x < 2**31:
            raise STError(f"LINT_TO_DINT overflow: {x}")
        return x
