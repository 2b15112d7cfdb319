"""Keyword arguments onto the C++ options objects, checked by name."""


def apply_keywords(options, keywords, what):
    """Sets each keyword as an attribute of `options`.

    An unknown name raises TypeError listing the known ones; a bad value raises the
    ValueError that the C++ setter gives (e.g. an unknown force model, with the choices).
    """
    known = sorted(n for n in dir(type(options)) if not n.startswith("_"))
    for name, value in keywords.items():
        if name not in known or callable(getattr(type(options), name, None)):
            fields = [n for n in known if not callable(getattr(type(options), n))]
            raise TypeError(f"{what}: unknown option '{name}' (options: {', '.join(fields)})")
        setattr(options, name, value)
    return options
