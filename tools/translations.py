"""The translation catalogue's tool: extract the translatable texts from the code, check the
Czech catalogue against them, update it, compile it.

    python tools/translations.py check      # what tests/test_translations.py checks
    python tools/translations.py update     # add new texts (empty Czech), drop unused ones
    python tools/translations.py compile    # write transformlab.mo from transformlab.po

docs/translations.md is the guide. A translatable text is a literal first argument (or the
argument the table ``CALLS`` names) of ``tr``, ``tr_n``, ``tr_ctx``, ``tr_lang``,
``tr_n_lang``, ``tr_ctx_lang`` and ``N_`` (state.i18n), of the notation's message
constructors (``_t``, ``_tn``, ``NotationError.build``, ``NotationError(column, "...")``)
and of ``transforms.errors.Reason``. A conditional expression of two literals counts as both;
an f-string is an error (its text cannot be looked up); a variable is the caller's business
(the literal it holds is marked with ``N_`` where it is written).
"""

from __future__ import annotations

import argparse
import ast
import io
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# The code whose texts are shown to students; tests, benchmarks and tools are not.
SOURCES = ("app.py", "about.py", "transforms", "state", "widgets", "cli")
PO = ROOT / "state" / "locale" / "cs" / "LC_MESSAGES" / "transformlab.po"
MO = PO.with_suffix(".mo")
PLURAL_FORMS = "nplurals=3; plural=(n==1) ? 0 : (n>=2 && n<=4) ? 1 : 2;"

# Callee name -> where the texts are: msgid, plural (or None), context (or None).
CALLS: dict[str, tuple[int, int | None, int | None]] = {
    "tr": (0, None, None),
    "tr_n": (0, 1, None),
    "tr_ctx": (1, None, 0),
    "tr_lang": (1, None, None),
    "tr_n_lang": (1, 2, None),
    "tr_ctx_lang": (2, None, 1),
    "N_": (0, None, None),
    "NC_": (1, None, 0),
    "_t": (0, None, None),
    "_tn": (0, 1, None),
    "Reason": (0, None, None),
    "translated": (0, None, None),
    "AnswerError": (0, None, None),
    "translated_n": (0, 1, None),
    "NotationError.build": (1, None, None),
    "NotationError": (1, None, None),
}

_FIELD = re.compile(r"(?<!\{)\{(\w*)(?:[!:][^{}]*)?\}(?!\})")
# Czech letters that English never has.
_CZECH = re.compile(r"[áčďéěíňóřšťúůýžÁČĎÉĚÍŇÓŘŠŤÚŮÝŽ]")
# The only Czech allowed in the code: the language's own name in the language menu.
CZECH_ALLOWED = {"Čeština", "čeština"}

# Modules whose Czech is still in the code (the deprecated state.i18n.register, a KindSpec's
# title_cs, inline Czech texts): they came to main before the catalogue and move their Czech
# into it as docs/translations.md says ("Deprecated: i18n.register"). Until then the test
# lets them be; every other module is held to the catalogue. Remove a file once converted.
NOT_YET_CONVERTED: set[str] = set()


def converted(where: str) -> bool:
    """Whether ``where`` ("path:line: ...") is in a module held to the catalogue."""
    return where.split(":")[0] not in NOT_YET_CONVERTED


@dataclass
class Message:
    msgid: str
    plural: str | None
    context: str | None
    locations: list[tuple[str, int]] = field(default_factory=list)

    @property
    def key(self) -> tuple[str | None, str]:
        return (self.context, self.msgid)


@dataclass
class Extraction:
    messages: dict[tuple[str | None, str], Message] = field(default_factory=dict)
    errors: list[str] = field(default_factory=list)
    registers: list[str] = field(default_factory=list)  # deprecated i18n.register callers
    czech: list[str] = field(default_factory=list)  # Czech literals left in the code

    def add(self, msgid, plural, context, where: tuple[str, int]) -> None:
        key = (context, msgid)
        found = self.messages.get(key)
        if found is None:
            self.messages[key] = Message(msgid, plural, context, [where])
            return
        if found.plural != plural:
            self.errors.append(
                f"{where[0]}:{where[1]}: {msgid!r} is used with the plural {plural!r} here but "
                f"{found.plural!r} at {found.locations[0][0]}:{found.locations[0][1]}"
            )
        found.locations.append(where)


def source_files(root: Path = ROOT) -> list[Path]:
    out = []
    for name in SOURCES:
        path = root / name
        out += [path] if path.is_file() else sorted(path.rglob("*.py"))
    return [p for p in out if "__pycache__" not in p.parts]


def _callee(func: ast.expr) -> str | None:
    """``tr`` for ``tr(...)`` and ``i18n.tr(...)``, ``NotationError.build``; a method of
    another object (``rect.translated(p)``) is not one of ours."""
    if isinstance(func, ast.Name):
        return func.id
    if isinstance(func, ast.Attribute) and isinstance(func.value, ast.Name):
        if func.value.id == "i18n":
            return func.attr
        return f"{func.value.id}.{func.attr}"
    return None


def _constants(tree: ast.Module) -> dict[str, str]:
    """Module-level names bound once to a string (``_EULER_RULE = "..."``), so that a
    template written as "literal" + NAME still counts as a literal."""
    out: dict[str, str] = {}
    for node in tree.body:
        if isinstance(node, ast.Assign) and len(node.targets) == 1:
            target = node.targets[0]
            if isinstance(target, ast.Name):
                try:
                    value = _literal(node.value, out)
                except TypeError:  # an f-string: not a constant
                    continue
                if isinstance(value, str):
                    out[target.id] = value
    return out


def _literal(node: ast.expr, names: dict[str, str]):
    """The string a node always is, or None; raises TypeError for an f-string."""
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return node.value
    if isinstance(node, ast.JoinedStr):
        raise TypeError("an f-string")
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Add):
        left, right = _literal(node.left, names), _literal(node.right, names)
        return left + right if isinstance(left, str) and isinstance(right, str) else None
    if isinstance(node, ast.Name):
        return names.get(node.id)
    return None


def _texts(node: ast.expr, names: dict[str, str], local=None) -> list[str] | None:
    """The literal(s) an argument can be: both branches of ``a if c else b``, or what a
    local variable is set to (``template = "..." if one else "..."``)."""
    if isinstance(node, ast.IfExp):
        body, orelse = _texts(node.body, names, local), _texts(node.orelse, names, local)
        return body + orelse if body is not None and orelse is not None else None
    if isinstance(node, ast.Name) and local and node.id in local:
        return local[node.id]
    value = _literal(node, names)
    return [value] if isinstance(value, str) else None


def _locals(func: ast.AST, names: dict[str, str]) -> dict[str, list[str]]:
    """Names that a function only ever sets to literals, and the literals."""
    found: dict[str, list[str] | None] = {}
    for node in ast.walk(func):
        if isinstance(node, ast.Assign):
            targets = [t.id for t in node.targets if isinstance(t, ast.Name)]
        elif isinstance(node, (ast.AnnAssign, ast.AugAssign)) and isinstance(node.target, ast.Name):
            targets = [node.target.id]
            if isinstance(node, ast.AugAssign) or node.value is None:
                found.update({t: None for t in targets})
                continue
        else:
            continue
        try:
            texts = _texts(node.value, names)
        except TypeError:
            texts = None
        for t in targets:
            if texts is None or found.get(t, []) is None:
                found[t] = None
            else:
                found[t] = found.get(t, []) + texts
    return {k: v for k, v in found.items() if v}


def _docstrings(tree: ast.Module) -> set[int]:
    ids = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                ids.add(id(body[0].value))
    return ids


def _imports_register(tree: ast.Module) -> bool:
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module == "state.i18n":
            if any(a.name == "register" for a in node.names):
                return True
    return False


def extract(root: Path = ROOT, files: list[Path] | None = None) -> Extraction:
    result = Extraction()
    for path in files or source_files(root):
        rel = path.relative_to(root).as_posix()
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=rel)
        names = _constants(tree)
        dicts = {
            t.id
            for n in tree.body
            if isinstance(n, ast.Assign) and isinstance(n.value, ast.Dict)
            for t in n.targets
            if isinstance(t, ast.Name)
        }
        register_name = _imports_register(tree)
        docstrings = _docstrings(tree)
        scope: dict[int, dict[str, list[str]]] = {}
        for func in ast.walk(tree):
            if isinstance(func, (ast.FunctionDef, ast.AsyncFunctionDef)):
                local = _locals(func, names)
                for inner in ast.walk(func):
                    scope[id(inner)] = local  # the innermost function is walked last
        for node in ast.walk(tree):
            if isinstance(node, ast.Constant) and isinstance(node.value, str):
                if id(node) not in docstrings and _CZECH.search(node.value):
                    if node.value.strip() not in CZECH_ALLOWED:
                        result.czech.append(f"{rel}:{node.lineno}: {node.value[:60]!r}")
            if not isinstance(node, ast.Call):
                continue
            _deprecated(node, rel, register_name, dicts, result)
            callee = _callee(node.func)
            spec = CALLS.get(callee or "")
            if spec is None:
                continue
            where = (rel, node.lineno)
            msg_at, plural_at, ctx_at = spec
            if len(node.args) <= max(i for i in spec if i is not None):
                continue  # not this API (another function of the same name, fewer args)
            texts = {}
            try:
                for part, at in (("msgid", msg_at), ("plural", plural_at), ("context", ctx_at)):
                    if at is not None:
                        texts[part] = _texts(node.args[at], names, scope.get(id(node)))
            except TypeError:
                result.errors.append(
                    f"{rel}:{node.lineno}: an f-string passed to {callee}(); pass a literal "
                    "with {fields} and the values as keyword arguments"
                )
                continue
            if texts["msgid"] is None:
                continue  # a variable: the literal it holds is marked (N_) where it is written
            plurals = texts.get("plural", [None])
            contexts = texts.get("context", [None])
            if plurals is None or contexts is None:
                result.errors.append(f"{rel}:{node.lineno}: {callee}(): a literal plural/context")
                continue
            for i, msgid in enumerate(texts["msgid"]):
                plural = plurals[min(i, len(plurals) - 1)]
                for context in contexts:
                    result.add(msgid, plural, context, where)
    return result


def _deprecated(node: ast.Call, rel: str, register_name: bool, dicts: set[str], result) -> None:
    """Czech handed to the deprecated register(): a dict written in the module (the shim's
    own plumbing passes a variable and is not listed)."""
    func = node.func
    callee = _callee(func)
    is_register = callee == "register" and (isinstance(func, ast.Attribute) or register_name)
    if is_register or callee == "register_messages":
        arg = node.args[0] if node.args else None
        if isinstance(arg, ast.Dict) or (isinstance(arg, ast.Name) and arg.id in dicts):
            result.registers.append(f"{rel}:{node.lineno}: {callee}({{...}})")
    elif callee in ("KindSpec", "Variant"):
        czech = [
            k.arg
            for k in node.keywords
            if k.arg in ("title_cs", "noun_cs", "messages") and not _empty(k.value)
        ]
        if callee == "Variant" and len(node.args) > 3:
            czech.append("title_cs")
        if czech:
            result.registers.append(f"{rel}:{node.lineno}: {callee}({', '.join(czech)}=...)")


def _empty(node: ast.expr) -> bool:
    return (isinstance(node, ast.Constant) and not node.value) or (
        isinstance(node, ast.Dict) and not node.keys
    )


# ---- the catalogue ------------------------------------------------------------------------


def fields_of(text: str) -> set[str]:
    return set(_FIELD.findall(text))


def read_catalogue(path: Path = PO):
    from babel.messages.pofile import read_po

    with open(path, "rb") as fp:
        return read_po(fp, locale="cs", domain="transformlab")


def czech(path: Path = PO) -> dict[tuple[str | None, str], str | tuple[str, ...]]:
    """(context, English) -> the Czech (a tuple of forms for a plural), as the .po has it."""
    return {
        (m.context, m.id if isinstance(m.id, str) else m.id[0]): (
            m.string if isinstance(m.string, str) else tuple(m.string)
        )
        for m in read_catalogue(path)
        if m.id
    }


def duplicate_entries(path: Path = PO) -> list[str]:
    """Entries whose (msgctxt, msgid) appears twice in the file (Babel keeps one silently)."""
    seen: dict[tuple[str | None, str], int] = {}
    out = []
    context = msgid = None
    part = None
    start = 0

    def flush():
        nonlocal context, msgid
        if msgid is not None and msgid != "":
            key = (context, msgid)
            if key in seen:
                out.append(
                    f"line {start}: {msgid!r} (context {context!r}) again after line {seen[key]}"
                )
            else:
                seen[key] = start
        context = msgid = None

    for lineno, raw in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        line = raw.strip()
        if line.startswith("#") or not line:
            continue
        if line.startswith("msgctxt "):
            flush()
            start, part, context = lineno, "msgctxt", _po_string(line[8:])
        elif line.startswith("msgid "):
            if part != "msgctxt":
                flush()
                start = lineno
            part, msgid = "msgid", _po_string(line[6:])
        elif line.startswith('"'):
            if part == "msgid":
                msgid += _po_string(line)
            elif part == "msgctxt":
                context += _po_string(line)
        else:
            part = "other"
    flush()
    return out


def _po_string(text: str) -> str:
    return ast.literal_eval(text)


def problems(extraction: Extraction | None = None, path: Path = PO) -> list[str]:
    """Everything wrong between the code and the Czech catalogue, one line each."""
    extraction = extraction or extract()
    out = list(extraction.errors)
    catalog = read_catalogue(path)
    if catalog.plural_forms != PLURAL_FORMS:
        out.append(
            f"the catalogue's Plural-Forms is {catalog.plural_forms!r}, not {PLURAL_FORMS!r}"
        )
    entries = {(m.context, m.id if isinstance(m.id, str) else m.id[0]): m for m in catalog if m.id}
    for key, msg in extraction.messages.items():
        where = f"{msg.locations[0][0]}:{msg.locations[0][1]}"
        entry = entries.get(key)
        if entry is None and not any(p not in NOT_YET_CONVERTED for p, _ in msg.locations):
            continue  # its Czech is still registered in the code
        label = repr(msg.msgid) + (f" (context {msg.context!r})" if msg.context else "")
        if entry is None:
            out.append(f"{where}: no Czech for {label}")
            continue
        if msg.plural is not None:
            if not entry.pluralizable or entry.id[1] != msg.plural:
                out.append(
                    f"{where}: the catalogue's entry for {label} needs the plural {msg.plural!r}"
                )
                continue
            forms = list(entry.string)
            if len(forms) != catalog.num_plurals or not all(forms):
                out.append(f"{where}: {label} needs all {catalog.num_plurals} Czech forms")
                continue
            wanted = fields_of(msg.msgid) | fields_of(msg.plural)
            for form in forms:
                got = fields_of(form)
                if not got <= wanted or not (wanted - {"n"}) <= got:
                    out.append(
                        f"{where}: {label}: the Czech {form!r} has the fields "
                        f"{sorted(got)}, the English {sorted(wanted)}"
                    )
        else:
            if entry.pluralizable:
                out.append(f"{where}: the catalogue has {label} with a plural; the code has none")
                continue
            if not entry.string:
                out.append(f"{where}: the Czech for {label} is empty")
                continue
            if fields_of(entry.string) != fields_of(msg.msgid):
                out.append(
                    f"{where}: {label}: the Czech {entry.string!r} has the fields "
                    f"{sorted(fields_of(entry.string))}, the English "
                    f"{sorted(fields_of(msg.msgid))}"
                )
        if entry.fuzzy:
            out.append(
                f"{where}: the Czech for {label} is marked fuzzy (check it, then remove the flag)"
            )
    for key, entry in entries.items():
        if key not in extraction.messages:
            out.append(
                f"{PO.name}:{entry.lineno}: {key[1]!r} (context {key[0]!r}) is used "
                "nowhere in the code: remove it (tools/translations.py update)"
            )
    out += [f"{PO.name}: {d}" for d in duplicate_entries(path)]
    return out


def compiled(catalog) -> bytes:
    from babel.messages.mofile import write_mo

    buf = io.BytesIO()
    write_mo(buf, catalog)
    return buf.getvalue()


def mo_is_current(po: Path = PO, mo: Path = MO) -> bool:
    """Whether the .mo holds exactly the .po's translations (compared as catalogues, so a .mo
    written by Poedit counts as well as one from ``compile``)."""
    import gettext

    if not mo.exists():
        return False
    with open(mo, "rb") as fp:
        have = gettext.GNUTranslations(fp)
    want = gettext.GNUTranslations(io.BytesIO(compiled(read_catalogue(po))))
    strip = lambda cat: {k: v for k, v in cat._catalog.items() if k != ""}  # noqa: E731
    return strip(have) == strip(want) and have.plural(5) == want.plural(5)


def update(path: Path = PO) -> tuple[int, int]:
    """Add the code's new texts (empty Czech) and drop the ones no code uses; (added, removed)."""
    from babel.messages.catalog import Catalog
    from babel.messages.pofile import write_po

    extraction = extract()
    old = read_catalogue(path) if path.exists() else Catalog(locale="cs")
    old_entries = {(m.context, m.id if isinstance(m.id, str) else m.id[0]): m for m in old if m.id}
    new = Catalog(
        locale="cs",
        domain="transformlab",
        project="TransformLab",
        header_comment=old.header_comment,
        fuzzy=False,
    )
    new.mime_headers = [(k, v) for k, v in old.mime_headers if k.lower() != "plural-forms"]
    new.mime_headers = [("Plural-Forms", PLURAL_FORMS)]
    added = 0
    for key, msg in sorted(extraction.messages.items(), key=lambda kv: kv[1].locations[0]):
        entry = old_entries.get(key)
        if entry is None and not any(p not in NOT_YET_CONVERTED for p, _ in msg.locations):
            continue  # its Czech is still in its module
        msgid = msg.msgid if msg.plural is None else (msg.msgid, msg.plural)
        if entry is not None and entry.pluralizable == (msg.plural is not None):
            string = entry.string
            flags, comments = entry.flags, entry.user_comments
        else:
            added += 1
            string = "" if msg.plural is None else ("",) * new.num_plurals
            flags, comments = (), ()
        locations = sorted({(p, None) for p, _ in msg.locations})
        new.add(
            msgid,
            string,
            locations=locations,
            flags=flags,
            user_comments=comments,
            context=msg.context,
        )
    removed = len(set(old_entries) - set(extraction.messages))
    buf = io.BytesIO()
    write_po(buf, new, width=100, include_lineno=False)
    path.write_bytes(buf.getvalue())
    return added, removed


def compile_mo(po: Path = PO, mo: Path = MO) -> None:
    mo.write_bytes(compiled(read_catalogue(po)))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("command", choices=("check", "update", "compile"))
    args = parser.parse_args(argv)
    if args.command == "update":
        added, removed = update()
        compile_mo()
        print(
            f"{PO.relative_to(ROOT)}: {added} new (without Czech yet), {removed} removed; "
            f"{MO.name} compiled"
        )
        return 0
    if args.command == "compile":
        compile_mo()
        print(f"wrote {MO.relative_to(ROOT)}")
        return 0
    extraction = extract()
    found = problems(extraction)
    if not mo_is_current():
        found.append(f"{MO.name} is older than {PO.name}: python tools/translations.py compile")
    found += [f"deprecated: {r}" for r in extraction.registers if converted(r)]
    found += [f"Czech in the code: {c}" for c in extraction.czech if converted(c)]
    waiting = sorted(
        {r.split(":")[0] for r in extraction.registers + extraction.czech}
        - {r.split(":")[0] for r in found}
    )
    if waiting:
        print(f"not yet converted (NOT_YET_CONVERTED): {', '.join(waiting)}")
    for line in found:
        print(line)
    print(f"{len(extraction.messages)} texts, {len(found)} problems")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
