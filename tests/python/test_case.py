"""granular_rods.Case: loading with --set overrides, dicts both ways, and CaseError naming the
JSON pointer with the executable's own message."""
import json

import pytest

import granular_rods as gr
from conftest import case_path, giraffe

PAPER_6_1 = case_path("paper/6.1_elastic")


def test_load_applies_overrides_as_set_does():
    case = gr.Case.load(PAPER_6_1, set={"/time/end": 0.01, "/time/dt": 2e-6, "/description": "short"})
    d = case.to_dict()
    assert (d["time"]["end"], d["time"]["dt"], d["description"]) == (0.01, 2e-6, "short")
    assert d["rods"][0]["name"] == "post" and case.file == PAPER_6_1


def test_a_dict_goes_in_and_comes_out_unchanged():
    with open(PAPER_6_1) as f:
        d = json.load(f)
    assert gr.Case.from_dict(d).to_dict() == d


@pytest.mark.parametrize("pointer, value", [("/time/dt", -1.0), ("/time/ennd", 1.0),
                                            ("/rods/0/diameter", "thick")])
def test_a_bad_case_raises_case_error_with_its_pointer_and_the_executables_message(tmp_path, pointer, value):
    with open(PAPER_6_1) as f:
        d = json.load(f)
    keys = pointer.strip("/").split("/")
    node = d
    for k in keys[:-1]:
        node = node[int(k)] if isinstance(node, list) else node[k]
    node[keys[-1]] = value
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(d))
    with pytest.raises(gr.CaseError) as error:
        gr.Case.load(str(bad))
    assert isinstance(error.value, ValueError)
    assert error.value.pointer == pointer and error.value.file == str(bad)
    checked = giraffe(bad, "--check")
    assert checked.returncode == 2
    assert f"giraffe: error: {error.value}" in checked.stderr.splitlines()
    with pytest.raises(gr.CaseError) as from_dict:
        gr.Case.from_dict(d, name=str(bad))
    assert str(from_dict.value) == str(error.value)


def test_a_bad_override_names_its_pointer():
    with pytest.raises(gr.CaseError) as error:
        gr.Case.load(PAPER_6_1, set={"/time/output_interval": [1, 2]})
    assert error.value.pointer == "/time/output_interval"
