"""Fixtures shared by the figure tests."""
import pytest

from compare.config import RunConfig


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """A tiny-mode run configuration writing into a fresh directory per test module."""
    return RunConfig(mode="tiny", output_dir=tmp_path_factory.mktemp("figures"), executor="serial")
