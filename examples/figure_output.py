"""The end shared by the example scripts: title the figure, lay it out, write it, print its path."""


def save(fig, out, title, dpi=100, **title_options):
    fig.suptitle(title, **title_options)
    fig.tight_layout()
    fig.savefig(out, dpi=dpi)
    print(out)
