"""The parameters file and every README's parameter table are the schema's, to the letter.

The generator writes them (``python -m coquad_bringup.schema_docs``); these tests fail on any
drift: a default, bound, unit, description or in-flight flag changed on one side only.
"""

from coquad_bringup import schema_docs
from coquad_model.params import load_node_parameters
from coquad_model.schema import ParameterSpec


def test_generated_files_have_not_drifted():
    stale = schema_docs.drifted()
    assert not stale, (f"{[str(p.relative_to(schema_docs.ROOT)) for p in stale]} differ from "
                       "the schema: run python -m coquad_bringup.schema_docs")


def test_every_node_reads_its_schema_defaults_from_the_file():
    for node, specs in schema_docs.schemas().items():
        values = load_node_parameters(schema_docs.CONFIG, node)
        for spec in specs.values():
            assert values[spec.name] == spec.default, (node, spec.name)
            assert type(values[spec.name]) is type(spec.default), (node, spec.name)


def test_each_readme_table_lists_every_parameter_of_its_section():
    for section, pkg in schema_docs.READMES.items():
        text = (schema_docs.ROOT / "src" / pkg / "README.md").read_text()
        assert f"<!-- parameters:{section} -->" in text, (pkg, section)
        for spec in schema_docs.sections()[section]:
            assert f"| `{spec.name}` | `{schema_docs.yaml_value(spec.default)}` |" in text


def test_a_changed_default_is_drift(monkeypatch):
    spec = schema_docs.shared_specs()[0]
    before = schema_docs.render_table("shared")
    changed = ParameterSpec(spec.name, spec.default * 2, spec.description, spec.min_value,
                            spec.max_value)
    monkeypatch.setattr(schema_docs, "shared_specs", lambda: (changed,))
    assert schema_docs.render_table("shared") != before
    assert "control_rate_hz: 500.0" in schema_docs.render_yaml()


def test_yaml_values_read_back_as_the_same_type():
    import yaml
    for v in (2e-05, 1.0e-12, 250.0, 3, True, "a", [1.9e-05, 0.0], -19.62):
        back = yaml.safe_load(f"x: {schema_docs.yaml_value(v)}")["x"]
        assert back == v and type(back) is type(v)
