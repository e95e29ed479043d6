"""The report's sections, one module per kind: the train's derivation, the tables, the other rooms' findings, the data sheets, the losses."""
