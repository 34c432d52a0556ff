# The `mitori` command-line tool arrives with the [contact] and [tools] issues (analyze,
# topics, echo, record, play, ...). Nothing is built here yet.
