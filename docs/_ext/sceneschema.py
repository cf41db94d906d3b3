"""The ``scene-schema`` directive: the scene-file reference, generated from the schema.

``.. scene-schema::`` renders :data:`apo_sym.apo.scene_schema.SCENE_SCHEMA` -- every
field with its type, whether it is required, and its ``description`` -- as one
table for the top level and one for each shared definition (pose, table,
fixture, shapes).  Nothing is typed in by hand: a field added to the schema
appears on the page.
"""

from __future__ import annotations

from typing import Any, ClassVar

from docutils import nodes
from docutils.parsers.rst import directives
from docutils.statemachine import StringList
from sphinx.util.docutils import SphinxDirective

_DEF_TITLES = {
    "pose": "Pose (storage and key frames)",
    "table": "Table",
    "fixture": "Fixture and obstacle",
    "frame": "Named frame",
    "rectangle": "rectangle",
    "regular_polygon": "regular_polygon",
    "l_shape": "l_shape",
    "edge": "Edge reference",
    "point": "Point",
    "polygon": "Vertex list",
    "name": "Name",
}


def _ref(name: str) -> str:
    return f":ref:`{name} <scene-{name.replace('_', '-')}>`"


def _type(schema: dict[str, Any]) -> str:
    """A short human description of a schema's type."""
    if "$ref" in schema:
        return _ref(schema["$ref"].rsplit("/", 1)[-1])
    if "const" in schema:
        return f"``{schema['const']!r}``".replace("'", '"')
    if "enum" in schema:
        return "one of " + ", ".join(f"``{v}``" for v in schema["enum"])
    if "properties" in schema:
        return "mapping (below)"
    if "oneOf" in schema:
        return " or ".join(_type(s) for s in schema["oneOf"])
    kind = schema.get("type")
    if kind == "array":
        items = _type(schema.get("items", {}))
        size = ""
        if schema.get("minItems") == schema.get("maxItems") and "minItems" in schema:
            size = f" of {schema['minItems']}"
        elif schema.get("minItems"):
            size = f" (at least {schema['minItems']})"
        return f"list{size} of {items}"
    if kind == "object":
        if "additionalProperties" in schema and isinstance(schema["additionalProperties"], dict):
            return f"mapping of name to {_type(schema['additionalProperties'])}"
        return "mapping (below)" if "properties" in schema else "mapping"
    if kind in ("number", "integer"):
        bounds = []
        if "minimum" in schema:
            bounds.append(f"≥ {schema['minimum']}")
        if "exclusiveMinimum" in schema:
            bounds.append(f"> {schema['exclusiveMinimum']}")
        if "maximum" in schema:
            bounds.append(f"≤ {schema['maximum']}")
        return kind + (f" ({', '.join(bounds)})" if bounds else "")
    if kind == "string":
        return "string"
    return "any"


def _cell(text: str) -> str:
    return " ".join(text.split())


def _table(rows: list[tuple[str, str, str, str]]) -> list[str]:
    out = [".. list-table::", "   :header-rows: 1", "   :widths: 22 26 8 44", ""]
    out += ["   * - Field", "     - Type", "     - Required", "     - Meaning"]
    for field, kind, required, text in rows:
        out += [f"   * - ``{field}``", f"     - {_cell(kind)}", f"     - {required}"]
        out += [f"     - {_cell(text) or '—'}"]
    return [*out, ""]


def _rows(schema: dict[str, Any], prefix: str = "") -> list[tuple[str, str, str, str]]:
    """Rows for an object's properties, nested objects flattened with a dotted path."""
    rows = []
    required = set(schema.get("required", []))
    for name, sub in schema.get("properties", {}).items():
        path = f"{prefix}{name}"
        rows.append(
            (path, _type(sub), "yes" if name in required else "", sub.get("description", ""))
        )
        if "$ref" in sub and not sub.get("description"):
            rows[-1] = (*rows[-1][:3], "see " + _type(sub))
        target = sub.get("items", sub) if sub.get("type") == "array" else sub
        for option in [target, *target.get("oneOf", [])]:
            if option.get("type") == "object" and "properties" in option:
                rows += _rows(option, f"{path}{'[]' if sub.get('type') == 'array' else ''}.")
    return rows


def schema_lines(schema: dict[str, Any]) -> list[str]:
    lines = ["Top level", "^^^^^^^^^", ""]
    lines += _table(_rows(schema))
    for name, sub in schema.get("$defs", {}).items():
        title = _DEF_TITLES.get(name, name)
        lines += [f".. _scene-{name.replace('_', '-')}:", "", title, "^" * len(title), ""]
        if sub.get("description"):
            lines += [_cell(sub["description"][0].upper() + sub["description"][1:]) + ".", ""]
        if "properties" in sub:
            lines += _table(_rows(sub))
            if "oneOf" in sub:
                keys = [" ".join(s.get("required", [])) for s in sub["oneOf"]]
                lines += ["Exactly one of " + ", ".join(f"``{k}``" for k in keys) + ".", ""]
            if "dependentRequired" in sub:
                for key, needs in sub["dependentRequired"].items():
                    lines += [f"``{key}`` needs ``{', '.join(needs)}``.", ""]
        else:
            lines += [f"Type: {_type({k: v for k, v in sub.items() if k != 'description'})}.", ""]
            if "pattern" in sub:
                lines += [f"Pattern: ``{sub['pattern']}``.", ""]
    return lines


def spatial_schema_lines() -> list[str]:
    """The lines of the spatial schema, its labels ``scene3d-*`` (apart from the planar ones)."""
    from apo_sym.apo3d.spatial_schema import SPATIAL_SCENE_SCHEMA

    return [
        line.replace("<scene-", "<scene3d-").replace(".. _scene-", ".. _scene3d-")
        for line in schema_lines(SPATIAL_SCENE_SCHEMA)
    ]


class SceneSchema(SphinxDirective):
    """Render the scene-file schema (``:spatial:``: the spatial one, :doc:`/scenefile3d`)."""

    option_spec: ClassVar[dict[str, Any]] = {"spatial": directives.flag}

    def run(self) -> list[nodes.Node]:
        from apo_sym.apo.scene_schema import SCENE_SCHEMA

        if "spatial" in self.options:
            lines, source = spatial_schema_lines(), "SPATIAL_SCENE_SCHEMA"
        else:
            lines, source = schema_lines(SCENE_SCHEMA), "SCENE_SCHEMA"
        container = nodes.section()
        container.document = self.state.document
        self.state.nested_parse(
            StringList(lines, source=source),
            0,
            container,
            match_titles=True,
        )
        return container.children


def setup(app):
    app.add_directive("scene-schema", SceneSchema)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
