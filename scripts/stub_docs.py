"""Keep the docstrings of ``python/impedance_control/_impedance.pyi`` equal to the extension's
own (the Rust doc comments pyo3 exposes as ``__doc__``), so editors show them on hover.

    python scripts/stub_docs.py          # rewrite the stub's docstrings from the installed extension
    python scripts/stub_docs.py --check  # exit 1, listing them, if any public item differs or has none

The signatures in the stub are written by hand, but for the classes whose keywords are a law's
description in the core (their constructor takes ``**params``): their ``__new__`` and
``set_params`` — signature, types and docstring — are generated from
``_impedance.law_parameters``, so a parameter added to a description appears here with no edit
(``set_params`` takes the description's run-time keywords).
"""

from __future__ import annotations

import argparse
import ast
import inspect
import json
import sys
from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple

STUB = Path(__file__).resolve().parents[1] / "python" / "impedance_control" / "_impedance.pyi"
DUNDERS_WITH_DOCS = ("__new__", "__enter__", "__exit__")
GENERATED = ("__new__", "set_params")  # the methods of a described class written from its description


def described(module: Any, name: str) -> bool:
    """Whether class ``name``'s keywords come from a description (``**params``)."""
    sig = getattr(getattr(module, name, None), "__text_signature__", None) or ""
    return "**params" in sig


def py_type(schema: Dict[str, Any]) -> str:
    """The stub type of one description field from its JSON Schema."""
    refs = {
        "Gain": "_ArrayLike",
        "FrameRef": "Union[str, int]",
        "Limits": "Union[SafetyLimits, Dict[str, Any]]",
        "Tank": "Union[EnergyTank, Dict[str, Any]]",
        "Axes": "Union[str, _ArrayLike]",
        "NonFinite": "str",
        "Pose": "Union[_ArrayLike, Dict[str, Any]]",
        "Friction": "Dict[str, Any]",
        "LimitAvoidance": "Dict[str, Any]",
        "Supervision": "Dict[str, Any]",
        "SelectedAxes": "Dict[str, Any]",
        "SensorAdmittance": "Dict[str, Any]",
    }
    options = schema.get("anyOf") or [schema]
    nullable = any(o.get("type") == "null" for o in options)
    kinds = []
    for o in options:
        t = o.get("type")
        if "$ref" in o:
            kinds.append(refs.get(o["$ref"].rsplit("/", 1)[-1], "Any"))
        elif t == "null":
            continue
        elif t == "boolean":
            kinds.append("bool")
        elif t == "number":
            kinds.append("float")
        elif t == "integer":
            kinds.append("int")
        elif t == "string":
            kinds.append("str")
        elif t == "array" or (isinstance(t, list) and "array" in t):
            item = o.get("items", {})
            if "$ref" in item:
                kinds.append(f"Sequence[{refs.get(item['$ref'].rsplit('/', 1)[-1], 'Any')}]")
            else:
                kinds.append("Sequence[bool]" if item.get("type") == "boolean" else "_ArrayLike")
            nullable = nullable or (isinstance(t, list) and "null" in t)
        elif isinstance(t, list):
            names = {"boolean": "bool", "number": "float", "integer": "int", "string": "str"}
            types = [names.get(x, "Any") for x in t if x != "null"]
            kinds.append(types[0] if len(types) == 1 else f"Union[{', '.join(types)}]")
            nullable = nullable or "null" in t
        else:
            kinds.append("Any")
    kind = kinds[0] if len(kinds) == 1 else f"Union[{', '.join(kinds)}]"
    return f"Optional[{kind}]" if nullable else kind


def default_text(schema: Dict[str, Any]) -> str:
    d = schema.get("default", ...)
    if d is None or isinstance(d, (bool, int, float, str)):
        return repr(d)
    return "..."


def keywords(module: Any, name: str) -> List[Tuple[str, bool, str, Dict[str, Any], bool]]:
    return [(n, r, d, json.loads(s), t) for n, r, d, s, t in module.law_parameters(name)]


def keyword_doc(module: Any, name: str) -> str:
    lines = ["Keywords (the core's description of this law; `params` gives them back):", ""]
    for n, required, doc, _, _ in keywords(module, name):
        lines.append(f"- ``{n}``{' (required)' if required else ''}: {doc}")
    return "\n".join(lines)


def set_params_source(module: Any, name: str, indent: str) -> str:
    """``set_params`` of described class ``name``: its run-time keywords, each optional."""
    inner = indent + "    "
    args = [f"{inner}self,", f"{inner}*,"]
    run_time = [(n, schema) for n, _, _, schema, t in keywords(module, name) if t]
    for n, schema in run_time:
        kind = py_type(schema)
        args.append(f"{inner}{n}: {kind if kind.startswith('Optional[') else f'Optional[{kind}]'} = ...,")
    doc = runtime_doc(module, [name, "set_params"]) or ""
    doc += "\n\nRun-time keywords: " + ", ".join(f"``{n}``" for n, _ in run_time) + "."
    return "\n".join([f"def set_params(", *args, f"{indent}) -> None:", f"{inner}{literal(doc, inner)}"])


def generates(module: Any, name: str, method: str) -> bool:
    """Whether method ``method`` of class ``name`` is written from its description (a
    described class's ``__new__``; its ``set_params`` where the class has one)."""
    return described(module, name) and (method == "__new__" or hasattr(getattr(module, name), method))


def generated_source(module: Any, path: List[str], node: ast.AST) -> Optional[str]:
    """The generated text of method ``path`` (``__new__`` or ``set_params`` of a described
    class), or None for a hand-written item."""
    if len(path) != 2 or path[1] not in GENERATED or not generates(module, path[0], path[1]):
        return None
    indent = " " * node.col_offset  # type: ignore[attr-defined]
    if path[1] == "__new__":
        return new_source(module, path[0], node, indent)  # type: ignore[arg-type]
    return set_params_source(module, path[0], indent)


def new_source(module: Any, name: str, node: Optional[ast.FunctionDef], indent: str) -> str:
    """``__new__`` of described class ``name``: its own arguments (types kept from the stub),
    then the description's keywords."""
    cls = getattr(module, name)
    own = [p for p in inspect.signature(cls).parameters.values() if p.kind != inspect.Parameter.VAR_KEYWORD]
    known: Dict[str, str] = {}
    if node is not None:
        for a in node.args.args + node.args.kwonlyargs:
            if a.annotation is not None:
                known[a.arg] = ast.unparse(a.annotation)
    inner = indent + "    "
    args = [f"{inner}cls,"]
    star = False
    for p in own:
        if p.kind == inspect.Parameter.KEYWORD_ONLY and not star:
            args.append(f"{inner}*,")
            star = True
        args.append(f"{inner}{p.name}: {known.get(p.name, 'Any')},")
    if not star:
        args.append(f"{inner}*,")
    for n, required, _, schema, _ in keywords(module, name):
        default = "" if required else f" = {default_text(schema)}"
        args.append(f"{inner}{n}: {py_type(schema)}{default},")
    doc = runtime_doc(module, [name, "__new__"]) or ""
    return "\n".join([f"def __new__(", *args, f"{indent}) -> {name}:", f"{inner}{literal(doc, inner)}"])


def runtime_doc(module: Any, path: List[str]) -> Optional[str]:
    if len(path) == 2 and path[1] == "__new__" and described(module, path[0]):
        doc = inspect.cleandoc(getattr(getattr(module, path[0]), "__doc__", "") or "")
        return f"{doc}\n\n{keyword_doc(module, path[0])}"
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
        text = generated_source(module, path, node)
        if text is not None:
            edits.append((node.lineno, node.col_offset, node.end_lineno, node.end_col_offset, text))  # type: ignore[attr-defined]
            continue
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
    lines = source.splitlines()
    found = items(ast.parse(source))
    paths = [p for p, _ in found]
    for name in sorted({p[0] for p in paths if described(module, p[0])}):
        for method in GENERATED:
            if generates(module, name, method) and [name, method] not in paths:
                bad.append(f"{name}.{method}: missing from the stub (add `def {method}(self, **changes: Any) -> None: ...` and run scripts/stub_docs.py)")
    for path, node in found:
        generated = generated_source(module, path, node)
        if generated is not None:
            indent = " " * node.col_offset  # type: ignore[attr-defined]
            have_text = "\n".join(lines[node.lineno - 1 : node.end_lineno])  # type: ignore[attr-defined]
            if have_text != indent + generated:
                bad.append(f"{'.'.join(path)}: the stub's signature or docstring is not the description's (run scripts/stub_docs.py)")
            continue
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
