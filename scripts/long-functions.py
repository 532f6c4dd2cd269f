#!/usr/bin/env python3
"""Lists the C++ functions under src/ longer than a limit (default 100 lines) and exits 1 if any.

A function's length runs from the first line of its signature (a multi-line signature counts
whole) to its closing brace. The scan is lexical, not a compiler: comments, string and character
literals (raw strings too) and preprocessor lines are blanked, then every brace block opened at
namespace, class or top-level scope whose header holds a parameter list is a function (lambdas
and blocks inside a function belong to it). Usage:
  scripts/long-functions.py [--max N] [--all] [PATH ...]   (default: src)
--all prints every function with its length, longest first.
"""
import argparse
import os
import re
import sys

CPP_ENDINGS = (".cpp", ".cc", ".h", ".hpp")


def blank_literals(text):
    """The text with comments, literals and preprocessor lines replaced by spaces (newlines kept)."""
    out = []
    i, n = 0, len(text)
    line_start = True
    while i < n:
        c = text[i]
        if line_start and c == "#":
            # a preprocessor line, with its backslash continuations
            while i < n and not (text[i] == "\n" and text[i - 1] != "\\"):
                out.append("\n" if text[i] == "\n" else " ")
                i += 1
            continue
        if c == "\n":
            line_start = True
            out.append(c)
            i += 1
            continue
        if not c.isspace():
            line_start = False
        if text.startswith("//", i):
            while i < n and text[i] != "\n":
                out.append(" ")
                i += 1
            continue
        if text.startswith("/*", i):
            end = text.find("*/", i + 2)
            end = n if end < 0 else end + 2
            out.extend("\n" if ch == "\n" else " " for ch in text[i:end])
            i = end
            continue
        raw = re.match(r'(?:u8|[uUL])?R"([^()\\ ]{0,16})\(', text[i:i + 24])
        if raw and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            close = text.find(")" + raw.group(1) + '"', i + raw.end())
            end = n if close < 0 else close + len(raw.group(1)) + 2
            out.extend("\n" if ch == "\n" else " " for ch in text[i:end])
            i = end
            continue
        if c in "\"'":
            # a digit separator (1'000) is not a character literal
            if c == "'" and i > 0 and text[i - 1].isalnum() and i + 1 < n and text[i + 1].isalnum():
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.extend(" " for _ in text[i:j + 1])
            i = j + 1
            continue
        out.append(c)
        i += 1
    return "".join(out)


def strip_parens(header):
    """The header with every parenthesised part removed (for the keyword checks)."""
    depth, out = 0, []
    for ch in header:
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
        elif depth == 0:
            out.append(ch)
    return "".join(out)


def block_kind(header):
    """'scope' (namespace, class, enum, extern "C"), 'function', or 'other' for a block's header."""
    flat = " ".join(strip_parens(header).split())
    if re.search(r"\b(namespace|class|struct|union|enum)\b", flat) and "(" not in header:
        return "scope"
    if re.match(r"^extern\b", flat) and "(" not in header:
        return "scope"
    if "(" not in header:
        return "other"  # an initializer: `const std::vector<Key> kKeys = {`
    if re.search(r"[^=!<>]=[^=]", flat) and "operator" not in flat:
        return "other"  # `auto x = Make(a, {` is data, not a definition
    return "function"


def functions(path):
    """(first line, last line, name) of every function defined in the file."""
    text = blank_literals(open(path, encoding="utf-8", errors="replace").read())
    found = []
    stack = []  # (kind, where its header starts) of the open blocks
    header_start = 0
    parens = 0  # open parentheses of the header being read
    for i, ch in enumerate(text):
        at_scope = not stack or stack[-1][0] == "scope"
        if at_scope and ch in "()":
            parens += 1 if ch == "(" else -1
        if ch == ";" and at_scope:
            header_start = i + 1
            parens = 0
        elif ch == "{" and at_scope and parens > 0:
            stack.append(("init", header_start))  # `f(const X& x = {})`: still the header
        elif ch == "{" and at_scope:
            header = text[header_start:i]
            if in_member_initializers(header):
                stack.append(("init", header_start))  # `: a_{x}`: still the header
            else:
                stack.append((block_kind(header), header_start))
                if stack[-1][0] == "scope":
                    header_start = i + 1  # a namespace's or class's body starts the next header
        elif ch == "{":
            stack.append(("inner", i))
        elif ch == "}" and stack:
            kind, start = stack.pop()
            if kind == "init":
                continue
            if kind == "function":
                first = signature_start(text, start, i)
                found.append((line_of(text, first), line_of(text, i), signature_name(text[first:i])))
            if not stack or stack[-1][0] == "scope":
                header_start = i + 1
                parens = 0
    return found


def in_member_initializers(header):
    """True for the brace of `Foo(int x) : a_{x}`: a constructor's member initializer list."""
    flat = " ".join(header.split())
    return bool(re.search(r"\)\s*(noexcept\s*)?:(?!:)", flat)) and bool(re.search(r"[\w>]\s*$", flat))


def signature_start(text, start, end):
    """Where the signature begins: the header's first text after any access specifier."""
    header = text[start:end]
    spec = None
    for spec in re.finditer(r"\b(public|private|protected)\s*:(?!:)", header):
        pass
    offset = spec.end() if spec else 0
    rest = header[offset:]
    return start + offset + len(rest) - len(rest.lstrip())


def signature_name(body):
    head = body[: body.find("(")] if "(" in body else body
    words = re.findall(r"[~\w:]+(?:<[^()]*>)?", head)
    return words[-1] if words else "?"


def line_of(text, pos):
    return text.count("\n", 0, pos) + 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max", type=int, default=100, help="longest allowed function (lines)")
    ap.add_argument("--all", action="store_true", help="print every function, longest first")
    ap.add_argument("paths", nargs="*", default=["src"])
    args = ap.parse_args()
    os.chdir(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    rows = []
    for root in args.paths:
        files = [root] if os.path.isfile(root) else sorted(
            os.path.join(d, f) for d, _, fs in os.walk(root) for f in fs if f.endswith(CPP_ENDINGS))
        for f in files:
            for first, last, name in functions(f):
                rows.append((last - first + 1, f, first, name))
    rows.sort(key=lambda r: (-r[0], r[1], r[2]))
    long_rows = [r for r in rows if r[0] > args.max]
    for length, f, first, name in rows if args.all else long_rows:
        print(f"{f}:{first}: {name}: {length} lines")
    if long_rows:
        print(f"long-functions: {len(long_rows)} function(s) over {args.max} lines", file=sys.stderr)
        return 1
    print(f"long-functions: {len(rows)} functions, none over {args.max} lines")
    return 0


if __name__ == "__main__":
    sys.exit(main())
