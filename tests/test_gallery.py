"""The figure gallery lists every registered figure with its SI reference and the command."""
from compare.gallery import SI_NOTES, gallery_markdown, write_gallery
from compare.registry import FIGURES


def test_every_registered_figure_has_its_si_note():
    assert set(SI_NOTES) == set(FIGURES)


def test_gallery_lists_each_figure_with_image_caption_and_command(tmp_path):
    text = gallery_markdown()
    for figure_id in FIGURES:
        assert f"## {figure_id}:" in text
        assert f"![{figure_id}]({figure_id}.png)" in text
        assert f"python -m compare make {figure_id} --force" in text
    path = write_gallery(tmp_path)
    assert path.read_text() == text


def test_gallery_says_how_each_figure_was_computed_from_its_csv_header(tmp_path):
    from compare.cache import write_data_csv
    import pandas as pd
    header = {"figure": "S1", "mode": "full", "computed_commit": "0123456789abcdef", "computed_dirty": False,
              "compute_seconds": 12.5, "compute_jobs": 2, "compute_executor": "process"}
    write_data_csv(pd.DataFrame({"x": [1.0]}), tmp_path / "S1_elements.csv", header)
    text = gallery_markdown({"S1": FIGURES["S1"]}, tmp_path)
    assert "- Computed: full mode, 12.5 s wall with 2 job(s), at commit 0123456789ab." in text
    write_data_csv(pd.DataFrame({"x": [1.0]}), tmp_path / "S1_elements.csv", {**header, "computed_dirty": True})
    assert "0123456789ab with uncommitted changes." in gallery_markdown({"S1": FIGURES["S1"]}, tmp_path)
    assert "- Computed:" not in gallery_markdown({"S2": FIGURES["S2"]}, tmp_path)  # no CSV of S2
