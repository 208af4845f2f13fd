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
