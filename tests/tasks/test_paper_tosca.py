"""The paper's Table 1, LESI on TOSCA, reproduced through the command line's code path; and LESI on
the McGill stand-in (SHREC'07's seven McGill classes) at the values the stand-in's issue measured."""

import pytest
from hydra import compose, initialize_config_dir

from pathlib import Path

from experiments.runner import run

CONF = Path(__file__).resolve().parents[2] / "conf"

PAPER_TOSCA_LESI = {"NN": 0.8684, "FT": 0.8456, "ST": 0.9430, "E": 0.4860, "DCG": 0.9244}


@pytest.mark.data
@pytest.mark.slow
def test_lesi_tosca_reproduces_table_1(tosca_dir, tmp_path):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose(config_name="config", overrides=["descriptor=lesi", "dataset=tosca", f"dataset.params.root={tosca_dir}",
                                                       "task.figures=false", "compute.prefetch=[]"])
    m = run(cfg, tmp_path)
    assert m["n_shapes"] == 76 and m["n_failed"] == 0
    for k, v in PAPER_TOSCA_LESI.items():
        assert round(m[k], 4) == v, (k, m[k], v)


#: measured with compute_features and the library's metrics when the stand-in was proposed
SHREC07_MCGILL_LESI = {"NN": 0.9500, "FT": 0.7455, "ST": 0.8842, "E": 0.6342, "DCG": 0.9289}


@pytest.mark.data
def test_lesi_on_the_mcgill_stand_in(shrec_dir, tmp_path):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose(config_name="config", overrides=["descriptor=lesi", "dataset=shrec07_mcgill",
                                                       f"dataset.params.root={shrec_dir}", "task.figures=false"])
    m = run(cfg, tmp_path)
    assert m["n_shapes"] == 140 and m["n_failed"] == 0 and m["dataset"] == "shrec07_mcgill"
    for k, v in SHREC07_MCGILL_LESI.items():
        assert round(m[k], 4) == v, (k, m[k], v)
