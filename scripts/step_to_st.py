#!/usr/bin/env python3
"""Translates inshape's real-time step (src/core/step/filter_state.h and the step's parts, filter_step.h first) into IEC 61131-3
Structured Text, at build time, for `inshape export --format st` (src/export/print_st.cpp).

The step is written once, in a C subset this translator enforces (anything else is an error naming
the line): static functions whose locals are declared at their top; a value is returned only by a
`return` that is the function's last statement; calls to isf_* functions stand alone or as the whole
right side of an assignment; loops `for (v = 0; v < n; ++v)` or `<=`; if / else if / else with
braces; no ?:, no pointer arithmetic, no casts but the ISF_* conversion macros.

Structured Text has no pointers, and a FUNCTION cannot reach a FUNCTION_BLOCK's variables, so every
call is expanded inline: a pointer parameter is bound to the path it was given (`&s->accel` makes
`p->level` the block variable S_ACCEL_LEVEL), a value parameter and every local become block
variables named after the function (isf_guard's `lo` is GUARD_LO), initialized where the expansion
starts, as C initializes them at each call. The state struct flattens into S_* variables, the
configuration into CFG_* constants (their values are filled in by the printer: @CFG_<FIELD>@). Loops
become FOR loops that never run a single iteration (one open-source compiler runs `FOR J := 0 TO 0`
zero times): `for (v = 0; v < n; ++v) B` is `FOR V := 0 TO n DO IF V < n THEN B END_IF; END_FOR;`.

The output is a C++ include with four raw strings: kStDecls (the VAR declarations, with @RING1@, @BLOCKS1@ and
@TAPS1@ for the array bounds), kStConfig (the VAR CONSTANT lines), kStReset, kStStep and kStPredict
(the bodies of isf_reset(s, c), Velocity := isf_step(s, c, Command) and
PredictedStop := isf_predicted_stop(s, c)).
"""

import re
import sys

TOKEN = re.compile(r"""
    (?P<ws>\s+) | (?P<comment>/\*.*?\*/) | (?P<line_comment>//[^\n]*) |
    (?P<pp>\#[^\n]*(?:\\\n[^\n]*)*) |
    (?P<num>\d+\.\d*(?:[eE][+-]?\d+)?|\d+[eE][+-]?\d+|\d+u?) |
    (?P<id>[A-Za-z_][A-Za-z0-9_]*) |
    (?P<op>->|\+\+|--|\+=|-=|\|=|&&|\|\||==|!=|<=|>=|<<|[-+*/%<>=!&|(){}\[\];,.])
""", re.VERBOSE | re.DOTALL)

TYPES = {"double": "LREAL", "isf_real": "LREAL", "bool": "BOOL", "int64_t": "LINT", "int32_t": "DINT", "uint32_t": "DWORD"}
STATUS = {"ISF_STATUS_VELOCITY_LIMIT": 1, "ISF_STATUS_ACCELERATION_LIMIT": 2, "ISF_STATUS_INVALID_COMMAND": 4,
          "ISF_STATUS_RETUNE_PENDING": 8, "ISF_STATUS_COMMAND_OUT_OF_RANGE": 64,
          "ISF_STATUS_PREDICTION_ESTIMATE": 128, "ISF_STATUS_DIRECTION_HELD": 256}
# The rounding slacks of filter_step.h for double (the ST translation is LREAL throughout).
CONSTANTS = {"ISF_NEVER": "-1099511627776", "ISF_SLACK_GUARD": "1.0E-12", "ISF_SLACK_OUTPUT": "1.0E-9",
             "ISF_SLACK_LIMIT": "1.0E-12", "ISF_SLACK_ULPS": "0.0"}
INTRINSICS = {"isf_max": "MAX", "isf_min": "MIN", "isf_max_i": "MAX", "fabs": "ABS"}


class Error(Exception):
    pass


def tokenize(text):
    toks, pos, line = [], 0, 1
    while pos < len(text):
        m = TOKEN.match(text, pos)
        if not m:
            raise Error(f"line {line}: unexpected character {text[pos]!r}")
        kind = m.lastgroup
        val = m.group(kind)
        if kind == "pp":
            toks.append(("pp", val, line))
        elif kind not in ("ws", "comment", "line_comment"):
            toks.append((kind, val, line))
        line += val.count("\n")
        pos = m.end()
    return toks


def strip_preprocessor(toks):
    """Drops #define/#ifndef/#endif lines and the #ifdef ISF_TRACE ... #endif blocks (native only)."""
    out, skip = [], 0
    for t in toks:
        if t[0] == "pp":
            d = t[1].split()
            if d[0] in ("#ifdef", "#ifndef", "#if"):
                if skip or (d[0] == "#ifdef" and d[1] == "ISF_TRACE"):
                    skip += 1
            elif d[0] == "#endif" and skip:
                skip -= 1
            continue
        if not skip:
            out.append(t)
    return out


class Parser:
    def __init__(self, toks):
        self.t = toks
        self.i = 0

    def peek(self, k=0):
        return self.t[self.i + k] if self.i + k < len(self.t) else ("eof", "", -1)

    def take(self, val=None, kind=None):
        t = self.peek()
        if (val is not None and t[1] != val) or (kind is not None and t[0] != kind):
            raise Error(f"line {t[2]}: expected {val or kind}, got {t[1]!r}")
        self.i += 1
        return t

    def at(self, val):
        return self.peek()[1] == val

    # ---- declarations ----
    def typedefs(self):
        structs = {}
        while self.peek()[0] != "eof":
            self.take("typedef")
            if self.peek()[1] == "ISF_REAL":
                # typedef ISF_REAL isf_real; (LREAL in ST: TYPES)
                self.take("ISF_REAL")
                self.take("isf_real")
                self.take(";")
                continue
            self.take("struct")
            self.take(kind="id")
            self.take("{")
            fields = []
            while not self.at("}"):
                if self.peek()[1] in ("ISF_RING", "ISF_SUMS", "ISF_BLOCKS"):
                    kind = self.take(kind="id")[1][4:]
                    kind = "RING" if kind == "SUMS" else kind
                    self.take("(")
                    name = self.take(kind="id")[1]
                    self.take(")")
                    self.take(";")
                    fields.append((name, "double", kind))
                    continue
                typ = self.take(kind="id")[1]
                name = self.take(kind="id")[1]
                size = None
                if self.at("["):
                    self.take("[")
                    size = self.take(kind="id")[1]
                    self.take("]")
                    if size != "ISF_MAX_TAPS":
                        raise Error(f"array size {size}")
                    size = "TAPS"
                self.take(";")
                fields.append((name, typ, size))
            self.take("}")
            alias = self.take(kind="id")[1]
            self.take(";")
            structs[alias] = fields
        return structs

    def functions(self):
        funcs = {}
        while self.peek()[0] != "eof":
            self.take("static")
            ret = self.take(kind="id")[1]
            name = self.take(kind="id")[1]
            self.take("(")
            params = []
            while not self.at(")"):
                const = False
                if self.at("const"):
                    self.take("const")
                    const = True
                typ = self.take(kind="id")[1]
                ptr = False
                if self.at("*"):
                    self.take("*")
                    ptr = True
                pname = self.take(kind="id")[1]
                params.append((pname, typ, ptr))
                if self.at(","):
                    self.take(",")
            self.take(")")
            body = self.block()
            funcs[name] = {"ret": ret, "params": params, "body": body, "line": self.peek()[2]}
        return funcs

    # ---- statements ----
    def block(self):
        self.take("{")
        stmts = []
        while not self.at("}"):
            stmts.append(self.statement())
        self.take("}")
        return stmts

    def statement(self):
        t = self.peek()
        if t[1] in TYPES or t[1] == "const":
            if t[1] == "const":
                self.take("const")
            typ = self.take(kind="id")[1]
            name = self.take(kind="id")[1]
            init = None
            if self.at("="):
                self.take("=")
                init = self.expr()
            self.take(";")
            return ("decl", typ, name, init, t[2])
        if t[1] == "if":
            return self.if_stmt()
        if t[1] == "for":
            self.take("for")
            self.take("(")
            var = self.take(kind="id")[1]
            self.take("=")
            start = self.expr()
            self.take(";")
            v2 = self.take(kind="id")[1]
            op = self.take()[1]
            bound = self.expr()
            self.take(";")
            self.take("++")
            v3 = self.take(kind="id")[1]
            self.take(")")
            if not (var == v2 == v3) or op not in ("<", "<="):
                raise Error(f"line {t[2]}: loops are for (v = a; v < n or v <= n; ++v)")
            return ("for", var, start, op, bound, self.block(), t[2])
        if t[1] == "return":
            self.take("return")
            e = self.expr()
            self.take(";")
            return ("return", e, t[2])
        # assignment or call
        lhs = self.expr()
        if self.at(";"):
            self.take(";")
            if lhs[0] != "call":
                raise Error(f"line {t[2]}: a statement is an assignment or a call")
            return ("callstmt", lhs, t[2])
        op = self.take()[1]
        if op not in ("=", "+=", "-=", "|="):
            raise Error(f"line {t[2]}: unsupported assignment {op}")
        rhs = self.expr()
        self.take(";")
        return ("assign", lhs, op, rhs, t[2])

    def if_stmt(self):
        line = self.take("if")[2]
        self.take("(")
        cond = self.expr()
        self.take(")")
        then = self.block()
        arms = [(cond, then)]
        other = None
        while self.at("else"):
            self.take("else")
            if self.at("if"):
                self.take("if")
                self.take("(")
                c = self.expr()
                self.take(")")
                arms.append((c, self.block()))
            else:
                other = self.block()
                break
        return ("if", arms, other, line)

    # ---- expressions (C precedence) ----
    LEVELS = [["||"], ["&&"], ["|"], ["&"], ["==", "!="], ["<", "<=", ">", ">="], ["<<"], ["+", "-"], ["*", "/", "%"]]

    def expr(self, level=0):
        if level == len(self.LEVELS):
            return self.unary()
        left = self.expr(level + 1)
        while self.peek()[1] in self.LEVELS[level] and self.peek()[0] == "op":
            op = self.take()[1]
            right = self.expr(level + 1)
            left = ("bin", op, left, right)
        return left

    def unary(self):
        t = self.peek()
        if t[1] in ("-", "!", "&") and t[0] == "op":
            self.take()
            return ("un", t[1], self.unary())
        return self.postfix(self.primary())

    def primary(self):
        t = self.take()
        if t[0] == "num":
            return ("num", t[1])
        if t[0] == "id":
            return ("id", t[1])
        if t[1] == "(":
            e = self.expr()
            self.take(")")
            return ("paren", e)
        raise Error(f"line {t[2]}: unexpected {t[1]!r}")

    def postfix(self, e):
        while True:
            if self.at("("):
                self.take("(")
                args = []
                while not self.at(")"):
                    args.append(self.expr())
                    if self.at(","):
                        self.take(",")
                self.take(")")
                e = ("call", e[1], args)
            elif self.at("->") or self.at("."):
                self.take()
                e = ("member", e, self.take(kind="id")[1])
            elif self.at("["):
                self.take("[")
                idx = self.expr()
                self.take("]")
                e = ("index", e, idx)
            else:
                return e


def st_number(text):
    if text.endswith("u"):
        return text[:-1]
    if re.fullmatch(r"\d+", text):
        return text
    m = re.fullmatch(r"(\d+)(?:\.(\d*))?(?:[eE]([+-]?\d+))?", text)
    whole, frac, exp = m.group(1), m.group(2) or "0", m.group(3)
    s = f"{whole}.{frac}"
    return s + (f"E{exp}" if exp else "")


class Translator:
    def __init__(self, structs, funcs):
        self.structs = structs
        self.funcs = funcs
        self.locals = {}  # ST name -> ST type
        self.active = []  # the expansion stack (no function inside itself)

    # The block variables of a struct path, flattened.
    def flatten(self, prefix, typ, out):
        for name, ftyp, size in self.structs[typ]:
            full = f"{prefix}_{name.upper()}"
            if ftyp in self.structs:
                self.flatten(full, ftyp, out)
            elif size == "RING":
                out.append((full, f"ARRAY[0..@RING1@] OF {TYPES[ftyp]}"))
            elif size == "BLOCKS":
                out.append((full, f"ARRAY[0..@BLOCKS1@] OF {TYPES[ftyp]}"))
            elif size == "TAPS":
                out.append((full, f"ARRAY[0..@TAPS1@] OF {TYPES[ftyp]}"))
            else:
                out.append((full, TYPES[ftyp]))

    def path(self, e, env):
        """A pointer-valued or struct-valued path as a flattened prefix."""
        if e[0] == "id":
            if e[1] not in env or env[e[1]][0] != "ref":
                raise Error(f"{e[1]} is not a pointer parameter")
            return env[e[1]][1]
        if e[0] == "un" and e[1] == "&":
            return self.path(e[2], env)
        if e[0] == "member":
            return self.path(e[1], env) + "_" + e[2].upper()
        raise Error(f"not a path: {e}")

    def ex(self, e, env):
        k = e[0]
        if k == "num":
            return st_number(e[1])
        if k == "id":
            n = e[1]
            if n in STATUS:
                return f"16#{STATUS[n]:08X}"
            if n in CONSTANTS:
                return CONSTANTS[n]
            if n in ("true", "false"):
                return n.upper()
            if n not in env:
                raise Error(f"unknown name {n}")
            kind, name = env[n]
            if kind == "ref":
                raise Error(f"pointer {n} used as a value")
            return name
        if k == "paren":
            return "(" + self.ex(e[1], env) + ")"
        if k == "un":
            if e[1] == "-":
                return "-" + self.ex(e[2], env)
            if e[1] == "!":
                return "NOT (" + self.ex(e[2], env) + ")"
            raise Error("address of a value")
        if k == "bin":
            op = {"||": "OR", "&&": "AND", "==": "=", "!=": "<>", "%": "MOD", "|": "OR"}.get(e[1], e[1])
            if e[1] in ("&", "<<"):
                raise Error(f"operator {e[1]} outside the ISF_* macros")
            return f"({self.ex(e[2], env)} {op} {self.ex(e[3], env)})"
        if k == "member":
            return self.path(e, env)
        if k == "index":
            return f"{self.path(e[1], env)}[{self.ex(e[2], env)}]"
        if k == "call":
            f, a = e[1], e[2]
            if f in INTRINSICS:
                return f"{INTRINSICS[f]}({', '.join(self.ex(x, env) for x in a)})"
            if f == "isf_clamp":
                return f"LIMIT({self.ex(a[1], env)}, {self.ex(a[0], env)}, {self.ex(a[2], env)})"
            if f == "ISF_F":
                return f"LINT_TO_LREAL({self.ex(a[0], env)})"
            if f == "ISF_L":
                return f"DINT_TO_LINT({self.ex(a[0], env)})"
            if f == "ISF_CENTER":
                return "0.0"  # filter_step.h: the double step's centre (ST is LREAL)
            if f == "ISF_D":
                return f"DINT_TO_LREAL({self.ex(a[0], env)})"
            if f == "ISF_SLOT":
                return f"LINT_TO_DINT(({self.ex(a[1], env)}) MOD CFG_RING)"
            raise Error(f"a call to {f} inside an expression (write it as its own assignment)")
        raise Error(f"expression {k}")

    def lvalue(self, e, env):
        if e[0] == "id":
            kind, name = env[e[1]]
            if kind == "ref":
                raise Error(f"assignment to pointer {e[1]}")
            return name
        return self.ex(e, env)

    def inline(self, fname, args, env, target, ind):
        if fname in self.active:
            raise Error(f"{fname} inside itself")
        f = self.funcs[fname]
        if len(args) != len(f["params"]):
            raise Error(f"{fname}: {len(args)} arguments for {len(f['params'])} parameters")
        self.active.append(fname)
        prefix = fname[4:].upper() if fname.startswith("isf_") else fname.upper()
        out = [f"{ind}(* {fname} *)"]
        inner = {}
        for (pname, ptyp, ptr), arg in zip(f["params"], args):
            if ptr:
                inner[pname] = ("ref", self.path(arg, env))
            else:
                name = f"{prefix}_{pname.upper()}"
                self.declare(name, TYPES[ptyp])
                out.append(f"{ind}{name} := {self.ex(arg, env)};")
                inner[pname] = ("val", name)
        body = f["body"]
        for st in body:
            if st[0] == "decl":
                name = f"{prefix}_{st[2].upper()}"
                self.declare(name, TYPES[st[1]])
                inner[st[2]] = ("val", name)
        for i, st in enumerate(body):
            if st[0] == "return" and i != len(body) - 1:
                raise Error(f"line {st[2]}: {fname}: return only as the last statement")
        out += self.stmts(body, inner, ind, target, prefix)
        self.active.pop()
        return out

    def declare(self, name, typ):
        if self.locals.get(name, typ) != typ:
            raise Error(f"{name} declared as {self.locals[name]} and {typ}")
        self.locals[name] = typ

    def stmts(self, body, env, ind, target, prefix):
        out = []
        for st in body:
            k = st[0]
            if k == "decl":
                if st[3] is not None:
                    out.append(f"{ind}{env[st[2]][1]} := {self.ex(st[3], env)};")
            elif k == "assign":
                _, lhs, op, rhs, line = st
                lv = self.lvalue(lhs, env)
                if rhs[0] == "call" and rhs[1] not in INTRINSICS and not rhs[1].startswith("ISF_") and rhs[1] != "isf_clamp":
                    if op != "=":
                        raise Error(f"line {line}: a call's result only by =")
                    out += self.inline(rhs[1], rhs[2], env, lv, ind)
                    continue
                r = self.ex(rhs, env)
                if op == "=":
                    out.append(f"{ind}{lv} := {r};")
                elif op == "|=":
                    out.append(f"{ind}{lv} := {lv} OR {r};")
                else:
                    out.append(f"{ind}{lv} := {lv} {op[0]} ({r});")
            elif k == "callstmt":
                out += self.inline(st[1][1], st[1][2], env, None, ind)
            elif k == "return":
                if target is None:
                    raise Error(f"line {st[2]}: a value returned where none is used")
                if st[1][0] == "call" and st[1][1].startswith("isf_") and st[1][1] not in INTRINSICS and st[1][1] != "isf_clamp":
                    out += self.inline(st[1][1], st[1][2], env, target, ind)
                else:
                    out.append(f"{ind}{target} := {self.ex(st[1], env)};")
            elif k == "if":
                _, arms, other, line = st
                for j, (cond, blk) in enumerate(arms):
                    out.append(f"{ind}{'IF' if j == 0 else 'ELSIF'} {self.ex(cond, env)} THEN")
                    out += self.stmts(blk, env, ind + "  ", target, prefix) or [f"{ind}  ;"]
                if other is not None:
                    out.append(f"{ind}ELSE")
                    out += self.stmts(other, env, ind + "  ", target, prefix) or [f"{ind}  ;"]
                out.append(f"{ind}END_IF;")
            elif k == "for":
                _, var, start, op, bound, blk, line = st
                v = env[var][1]
                b = self.ex(bound, env)
                if self.ex(start, env) != "0":
                    raise Error(f"line {line}: loops start at 0")
                # Never a single iteration: FOR v := 0 TO n runs n + 1 >= 2 times when the C loop
                # runs at all (n >= 1 for <, n >= 0 for <=), the guard keeps the C loop's count.
                top = b if op == "<" else f"{b} + 1"
                out.append(f"{ind}FOR {v} := 0 TO {top} DO")
                out.append(f"{ind}  IF {v} {op} {b} THEN")
                out += self.stmts(blk, env, ind + "    ", target, prefix)
                out.append(f"{ind}  END_IF;")
                out.append(f"{ind}END_FOR;")
        return out


def main(argv):
    paths = [a for a in argv[1:] if a != "-o"]
    out_path = argv[argv.index("-o") + 1]
    paths.remove(out_path)
    # The state, then the step's parts in order (src/core/sources.cmake inshape_step_sources).
    state_text = open(paths[0]).read()
    step_text = "".join(open(p).read() for p in paths[1:])
    structs = Parser(strip_preprocessor(tokenize(state_text))).typedefs()
    funcs = Parser(strip_preprocessor(tokenize(step_text))).functions()
    tr = Translator(structs, funcs)
    # The roots: the state s (S_*), the configuration c (CFG_*).
    env = {"s": ("ref", "S"), "c": ("ref", "CFG")}
    state = []
    tr.flatten("S", "isf_state", state)
    reset = tr.inline("isf_reset", [("id", "s"), ("id", "c")], env, None, "  ")
    env["Command"] = ("val", "Command")
    step = tr.inline("isf_step", [("id", "s"), ("id", "c"), ("id", "Command")], env, "Velocity", "  ")
    predict = tr.inline("isf_predicted_stop", [("id", "s"), ("id", "c")], env, "PredictedStop", "  ")
    decls = [f"  {n} : {t};" for n, t in state] + [f"  {n} : {t};" for n, t in sorted(tr.locals.items())]
    config = []
    for name, typ, size in structs["isf_config"]:
        config.append(f"  CFG_{name.upper()} : {TYPES[typ]} := @CFG_{name.upper()}@;")
    config.append("  CFG_RING : LINT := @CFG_RING@;")

    def raw(name, lines):
        return f'static const char {name}[] = R"ISF_ST(\n' + "\n".join(lines) + '\n)ISF_ST";\n'

    with open(out_path, "w") as f:
        f.write("// Generated from src/core/step/ by scripts/step_to_st.py: do not edit.\n")
        f.write(raw("kStDecls", decls) + raw("kStConfig", config) + raw("kStReset", reset) + raw("kStStep", step)
                + raw("kStPredict", predict))


if __name__ == "__main__":
    try:
        main(sys.argv)
    except Error as e:
        sys.exit(f"step_to_st.py: src/core/step/: {e}")
