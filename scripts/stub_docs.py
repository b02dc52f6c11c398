"""Keep the docstrings of ``python/impedance_control/_impedance.pyi`` equal to the extension's
own (the Rust doc comments pyo3 exposes as ``__doc__``), so editors show them on hover.

    python scripts/stub_docs.py          # rewrite the stub's docstrings from the installed extension
    python scripts/stub_docs.py --check  # exit 1, listing them, if any public item differs or has none

The signatures in the stub are written by hand; only docstrings are generated.
"""

from __future__ import annotations

import argparse
import ast
import inspect
import sys
from pathlib import Path
from typing import Any, List, Optional, Tuple

STUB = Path(__file__).resolve().parents[1] / "python" / "impedance_control" / "_impedance.pyi"
DUNDERS_WITH_DOCS = ("__new__", "__enter__", "__exit__")


def runtime_doc(module: Any, path: List[str]) -> Optional[str]:
    obj = module
    for i, name in enumerate(path):
        if name == "__new__" and i == len(path) - 1:
            break  # a pyo3 class's constructor is documented by the class's doc comment
        obj = getattr(obj, name, None)
        if obj is None:
            return None
    doc = getattr(obj, "__doc__", None)
    return inspect.cleandoc(doc) if doc else None


def literal(doc: str, indent: str) -> str:
    text = doc.replace("\\", "\\\\").replace('"""', '\\"\\"\\"')
    lines = text.splitlines()
    body = "\n".join([lines[0]] + [(indent + line) if line else "" for line in lines[1:]])
    end = f"\n{indent}" if len(lines) > 1 else ""
    return f'"""{body}{end}"""'


def items(tree: ast.Module) -> List[Tuple[List[str], ast.AST]]:
    out: List[Tuple[List[str], ast.AST]] = []
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)) and not node.name.startswith("_"):
            out.append(([node.name], node))
            if isinstance(node, ast.ClassDef):
                for sub in node.body:
                    if isinstance(sub, ast.FunctionDef) and (not sub.name.startswith("_") or sub.name in DUNDERS_WITH_DOCS):
                        out.append(([node.name, sub.name], sub))
    return out


def stub_doc(node: ast.AST) -> Optional[str]:
    body = getattr(node, "body", [])
    if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str):
        return inspect.cleandoc(body[0].value.value)
    return None


def rewrite(source: str, module: Any) -> Tuple[str, List[str]]:
    tree = ast.parse(source)
    lines = source.splitlines(keepends=True)
    missing: List[str] = []
    # Edits from the bottom up so earlier positions stay valid: (line, col, end line, end col, text).
    edits = []
    for path, node in items(tree):
        doc = runtime_doc(module, path)
        if not doc:
            missing.append(".".join(path))
            continue
        indent = " " * (node.col_offset + 4)  # type: ignore[attr-defined]
        first = node.body[0]  # type: ignore[attr-defined]
        has_doc = stub_doc(node) is not None
        if isinstance(node, ast.ClassDef):
            if has_doc:
                edits.append((first.lineno, first.col_offset, first.end_lineno, first.end_col_offset, literal(doc, indent)))
            else:
                # Before the first statement of the body (its decorators included).
                starts = [first.lineno] + [d.lineno for d in getattr(first, "decorator_list", [])]
                at = min(starts)
                edits.append((at, 0, at, 0, f"{indent}{literal(doc, indent)}\n"))
        else:
            if has_doc:
                edits.append((first.lineno, first.col_offset, first.end_lineno, first.end_col_offset, literal(doc, indent)))
            else:
                # `def f(...) -> T: ...` : the ellipsis becomes the docstring on its own line.
                edits.append((first.lineno, first.col_offset, first.end_lineno, first.end_col_offset, f"\n{indent}{literal(doc, indent)}"))
    def chars(line: int, col: int) -> int:
        # ast's column offsets count UTF-8 bytes; the text is indexed by characters.
        text = lines[line - 1] if line - 1 < len(lines) else ""
        return len(text.encode("utf-8")[:col].decode("utf-8"))

    for line, col, end_line, end_col, text in sorted(edits, key=lambda e: (e[0], e[1]), reverse=True):
        start = sum(len(x) for x in lines[: line - 1]) + chars(line, col)
        end = sum(len(x) for x in lines[: end_line - 1]) + chars(end_line, end_col)
        joined = "".join(lines)
        joined = joined[:start] + text + joined[end:]
        lines = joined.splitlines(keepends=True)
    out = "".join(lines)
    # A docstring after `...:` leaves `: \n`: tidy the trailing space.
    out = "\n".join(line.rstrip() for line in out.split("\n"))
    return out, missing


def differences(source: str, module: Any) -> List[str]:
    bad = []
    for path, node in items(ast.parse(source)):
        want = runtime_doc(module, path)
        have = stub_doc(node)
        if not want:
            bad.append(f"{'.'.join(path)}: no docstring in the extension (add a Rust doc comment)")
        elif have != want:
            bad.append(f"{'.'.join(path)}: the stub's docstring {'is missing' if have is None else 'differs'}")
    return bad


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--check", action="store_true", help="only check; exit 1 on a difference")
    args = parser.parse_args()
    from impedance_control import _impedance

    source = STUB.read_text(encoding="utf-8")
    if args.check:
        bad = differences(source, _impedance)
        for b in bad:
            print(b)
        return 1 if bad else 0
    new, missing = rewrite(source, _impedance)
    STUB.write_text(new, encoding="utf-8")
    for m in missing:
        print(f"{m}: no docstring in the extension (add a Rust doc comment)")
    bad = differences(new, _impedance)
    return 1 if bad or missing else 0


if __name__ == "__main__":
    sys.exit(main())
