"""cotrack.InputError: bad input, reported as the command line reports it."""


class InputError(ValueError):
    """Bad user input: a scenario, an override, an option.

    ``str(error)`` is the one line the command line prints after ``cotrack: error:``
    ("file:line: key: message"); the parts are attributes:

    file     the file as given, "<embedded paper scenario>", "--set", "<text>", or an
             option's name such as "--param"
    line     1-based line, 0 when the source has no lines
    key      the dotted key, e.g. "controller.period" (empty for the whole document)
    message  what was expected, without the location
    """

    def __init__(self, text, file="", line=0, key="", message=None):
        super().__init__(text)
        self.file = file
        self.line = line
        self.key = key
        self.message = text if message is None else message

    def __reduce__(self):  # picklable (Dask sends errors back from its workers)
        return (type(self), (str(self), self.file, self.line, self.key, self.message))
