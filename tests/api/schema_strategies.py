"""Hypothesis strategies for requests described by the OpenAPI document: valid bodies drawn from
the request schemas, and invalid ones mutated from them (a field dropped, a wrong type, an unknown
field, a number out of range, garbage bytes)."""

import json

from hypothesis import strategies as st

ODD_STRINGS = st.sampled_from(["", "x", "é", "\u0000", "\uffff", "../../etc/passwd", "%FF", " ",
                               "a" * 300, "NaN", "-1", "job-1", "arm", "base", "RRTConnect"])
ODD_NUMBERS = st.sampled_from([0, -1, 1e308, -1e308, 1e-300, 3.5, 2 ** 53, -(2 ** 63), 90, 6.3,
                               1000.5, 50001])


class SchemaStrategies:
    def __init__(self, document):
        self.document = document

    def resolve(self, schema):
        while "$ref" in schema:
            ref = schema["$ref"]
            node = self.document
            for part in ref.lstrip("#/").split("/"):
                node = node[part]
            schema = node
        return schema

    def valid(self, schema, depth=0):
        """Values the schema accepts (approximately: enough to reach deep into the parsers)."""
        schema = self.resolve(schema)
        if depth > 6:
            return st.just({}) if schema.get("type") == "object" else st.just(0)
        for key in ("oneOf", "anyOf"):
            if key in schema:
                return st.one_of([self.valid(s, depth + 1) for s in schema[key]])
        if "allOf" in schema:
            return self.valid(schema["allOf"][0], depth + 1)
        if "enum" in schema:
            return st.sampled_from(schema["enum"])
        kind = schema.get("type")
        if kind == "object" or "properties" in schema:
            properties = schema.get("properties", {})
            required = set(schema.get("required", []))
            fixed = {name: self.valid(p, depth + 1) for name, p in properties.items()
                     if name in required}
            optional = {name: self.valid(p, depth + 1) for name, p in properties.items()
                        if name not in required}
            return st.fixed_dictionaries(fixed, optional=optional)
        if kind == "array":
            low = schema.get("minItems", 0)
            high = schema.get("maxItems", max(low, 4))
            return st.lists(self.valid(schema.get("items", {}), depth + 1), min_size=low,
                            max_size=min(high, low + 4))
        if kind == "integer":
            low = schema.get("minimum", -10)
            high = schema.get("maximum", low + 100)
            return st.integers(min_value=int(low), max_value=int(min(high, low + 1000)))
        if kind == "number":
            low = schema.get("minimum", -10.0)
            high = schema.get("maximum", 10.0)
            if high < low:
                high = low + 1
            return st.floats(min_value=low, max_value=high, allow_nan=False,
                             allow_infinity=False)
        if kind == "boolean":
            return st.booleans()
        if kind == "string":
            return ODD_STRINGS
        return st.one_of(st.integers(-5, 5), st.booleans(), ODD_STRINGS)

    def mutated(self, schema):
        """Bodies the schema does not accept, usually: a valid one changed in one place."""
        def mutate(value, draw):
            choice = draw(st.integers(0, 5))
            if isinstance(value, dict) and value and choice < 2:
                key = draw(st.sampled_from(sorted(value)))
                if choice == 0:
                    value.pop(key)
                else:
                    value[key] = draw(st.one_of(ODD_STRINGS, ODD_NUMBERS, st.none(),
                                                st.lists(st.integers(), max_size=3)))
            elif isinstance(value, dict) and choice == 2:
                value[draw(ODD_STRINGS)] = draw(ODD_NUMBERS)
            elif choice == 3:
                return draw(st.one_of(ODD_NUMBERS, ODD_STRINGS, st.lists(st.integers())))
            elif isinstance(value, dict):
                for key in list(value)[:1]:
                    value[key] = mutate(value[key], draw) if isinstance(value[key], dict) \
                        else draw(ODD_NUMBERS)
            return value

        @st.composite
        def strategy(draw):
            return mutate(draw(self.valid(schema)), draw)

        return strategy()


def body_bytes(value):
    return json.dumps(value).encode()
