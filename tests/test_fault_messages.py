"""Messages kept whole (issue 18): MuJoCo's XML errors reach the user with the element
and the line of the file, which MuJoCo puts on the second line of its message."""

from __future__ import annotations

import pytest
from conftest import compose_config

from rhonn_mj.runners.exit_status import SettingError
from rhonn_mj.runners.experiment import run

MODEL = """<mujoco>
  <worldbody>
    <body name="b">
      <joint name="j" type="hinge"/>
      <geom type="sphere" size="0.1" bogus="1"/>
    </body>
  </worldbody>
  <actuator><motor name="m" joint="j"/></actuator>
</mujoco>
"""


@pytest.mark.parametrize(
    "text, where",
    [(MODEL, "Element 'geom', line 5"), (MODEL[:40], "Line number=3")],
    ids=["schema", "truncated"],
)
def test_an_mjcf_error_names_its_element_and_line(tmp_path, text, where):
    path = tmp_path / "model.xml"
    path.write_text(text)
    cfg = compose_config(
        "plant=mjcf", f"plant.mjcf={path}", "plant.actuator=m", "plant.sensor=s", "recording=off"
    )
    with pytest.raises(SettingError) as info:
        run(cfg, out_dir=tmp_path / "run", quiet=True)
    message = str(info.value)
    assert message.startswith("plant.mjcf:") and where in message and "\n" not in message
    assert not (tmp_path / "run").exists() or not any((tmp_path / "run").iterdir())
